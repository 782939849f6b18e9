# web/: the HTTP API and pages (cpp-httplib). A thin face over the orchestrator's store.
# Debian's cpp-httplib 0.11 ships the header and a shared library, no CMake package.
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)

set(SETTLER_OPENAPI_CPP ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${SETTLER_OPENAPI_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/docs/openapi.json -DOUT=${SETTLER_OPENAPI_CPP}
          -DNAME=openapi_document -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/docs/openapi.json ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  COMMENT "Embedding docs/openapi.json"
  VERBATIM)

add_library(settler_web pages.cpp server.cpp svg.cpp ${SETTLER_OPENAPI_CPP})
target_include_directories(settler_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(settler_web PRIVATE ${HTTPLIB_INCLUDE_DIR})
target_link_libraries(settler_web PUBLIC settler_orchestrator PRIVATE ${HTTPLIB_LIBRARY})
