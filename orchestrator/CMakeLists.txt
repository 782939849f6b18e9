# orchestrator/: the durable queue (SQLite), workers as child processes, campaigns. Depends on
# the engine (scene builder) only; knows nothing of HTTP.
find_package(SQLite3 REQUIRED)

# The SQL migrations of schema/migrations, compiled in (embed_migrations.cmake).
file(GLOB SETTLER_MIGRATION_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schema/migrations/*.sql)
string(REPLACE ";" "|" SETTLER_MIGRATION_LIST "${SETTLER_MIGRATION_FILES}")
set(SETTLER_MIGRATIONS_CPP ${CMAKE_CURRENT_BINARY_DIR}/migrations_data.cpp)
add_custom_command(
  OUTPUT ${SETTLER_MIGRATIONS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SETTLER_MIGRATIONS_CPP} "-DFILES=${SETTLER_MIGRATION_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  DEPENDS ${SETTLER_MIGRATION_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  COMMENT "Embedding the SQL migrations"
  VERBATIM)

# The paper's diagram as data (schema/reference/paper-diagram.json), compiled in.
set(SETTLER_REFERENCE_JSON ${PROJECT_SOURCE_DIR}/schema/reference/paper-diagram.json)
set(SETTLER_REFERENCE_CPP ${CMAKE_CURRENT_BINARY_DIR}/paper_reference.cpp)
add_custom_command(
  OUTPUT ${SETTLER_REFERENCE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SETTLER_REFERENCE_CPP} -DIN=${SETTLER_REFERENCE_JSON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  DEPENDS ${SETTLER_REFERENCE_JSON} ${CMAKE_CURRENT_SOURCE_DIR}/embed_reference.cmake
  COMMENT "Embedding the paper's diagram"
  VERBATIM)

add_library(settler_orchestrator
  compare.cpp
  daemon.cpp
  estimate.cpp
  executor.cpp
  migrations.cpp
  queue_bench.cpp
  refine.cpp
  report.cpp
  resolution.cpp
  result_row.cpp
  slurm_executor.cpp
  sqlite.cpp
  store.cpp
  sweep.cpp
  ${SETTLER_MIGRATIONS_CPP}
  ${SETTLER_REFERENCE_CPP}
)
target_include_directories(settler_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(settler_orchestrator PUBLIC settler_engine SQLite::SQLite3 fmt::fmt
                                                  nlohmann_json::nlohmann_json)
