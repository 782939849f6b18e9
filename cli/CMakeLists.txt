# cli/: the `settler` binary, main and the verb table.
add_executable(settler main.cpp input.cpp verb_bench.cpp verb_run.cpp verb_classify.cpp verb_queue.cpp verb_scene.cpp verb_demo.cpp verb_report.cpp state_dir.cpp)
target_link_libraries(settler PRIVATE settler_web settler_orchestrator settler_engine CLI11::CLI11)
