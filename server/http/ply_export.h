// File: ply_export.h
//
// The viewer's "download .ply": the current avatar of a page — its identity posed by its current
// FLAME parameters — as a standard 3DGS .ply (core/io/ply.h), SH in world axes. The request is a
// gaia.v1.RenderRequest in JSON (identity_id and frame; output is ignored), validated like Render
// (ParamsFromFrame, a registered identity); the work runs on the executor like any render.
//
//   ExportPly(runtime, body, [](PlyReply reply) { Send(reply.http_status, reply.body); });
#pragma once

#include <functional>
#include <string>

#include "server/avatar_runtime.h"

namespace gaia {

struct PlyReply {
  int http_status = 200;  // 400 bad request, 404 unknown identity, 503 busy
  std::string content_type;
  std::string body;       // the .ply, or an error naming the field
};

// Calls `done` once, on the executor thread or (for bad requests) before returning.
void ExportPly(AvatarRuntime& runtime, const std::string& request_json, std::function<void(PlyReply)> done);

}  // namespace gaia
