# web/: the HTTP API and pages over GNU libmicrohttpd (an event loop: slow or streaming clients
# hold no thread). A thin face over the orchestrator's store.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MICROHTTPD REQUIRED IMPORTED_TARGET libmicrohttpd)

set(SETTLER_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${SETTLER_OPENAPI_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/docs/openapi.json -DOUT=${SETTLER_OPENAPI_CPP}
          -DNAME=openapi_document -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/docs/openapi.json ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  COMMENT "Embedding docs/openapi.json"
  VERBATIM)

add_library(settler_web campaign_report.cpp front_door.cpp http.cpp job_files.cpp motion_view.cpp pages.cpp request_head.cpp route_pattern.cpp server.cpp svg.cpp ${SETTLER_OPENAPI_CPP})
target_include_directories(settler_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(settler_web PUBLIC settler_orchestrator PRIVATE PkgConfig::MICROHTTPD)
