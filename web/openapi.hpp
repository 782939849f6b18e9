// The OpenAPI document of the HTTP API: docs/openapi.json, compiled in at build time.
#pragma once

#include <string>

namespace settler::web {

const std::string& openapi_document();

}  // namespace settler::web
