// File: server_options.h — gaia-server's settings (its flags, server_main.cc).
#pragma once

#include <cstddef>
#include <string>

#include "core/face/face_analysis.h"

namespace gaia {

// Where deploy/fetch-web-modules.sh puts the viewer page's npm JavaScript (server/http/web_modules.h).
inline constexpr char kDefaultWebModulesDir[] = "/usr/local/share/gaia/web-modules";

struct ServerOptions {
  std::string host = "0.0.0.0";
  int port = 50051;                  // 0 = an ephemeral port (printed)
  int threads = 0;                   // render threads; 0 = all hardware threads
  size_t cache_mb = 1024;            // identity cache budget
  std::string head_model = "procedural";
  std::string generator = "procedural";
  std::string weights;               // --generator neural: GAIA safetensors weights
  std::string expression_approx = "none";  // --generator neural: none | lowrank:K[:N]
  int max_streams = 16;
  int max_streams_per_client = 0;    // 0 = no per-client limit (client = token, else peer address)
  int max_resolution = 2048;
  std::string data_dir;              // identity registry; empty = in memory
  std::string face_models = kDefaultFaceModelsDir;  // face-api's weights (identities from photos)
  bool face_models_set = false;      // --face-models given: a wrong folder stops the server
  int uv_resolution = 256;
  int metrics_port = -1;
  int http_port = -1;                // browser viewer (docs/viewer.md); 0 = any free port, −1 = off
  std::string web_modules = kDefaultWebModulesDir;  // the viewer page's npm JavaScript (fzstd)
  bool web_modules_set = false;      // --web-modules given: a wrong folder stops the server
  std::string tls_cert, tls_key;     // TLS when both are set
  std::string auth_tokens;           // file of bearer tokens; empty = no authentication             // Prometheus /metrics; 0 = any free port, −1 = off
  int max_message_bytes = 4 << 20;   // no response message is larger
  double drain_seconds = 5.0;        // SIGTERM: time streams get to finish
};

}  // namespace gaia
