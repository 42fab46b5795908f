# libFuzzer targets (clang; the `fuzz` preset): the parsers of the files and requests clients and
# operators hand to GAIA. Only the sources the targets need are compiled (no gRPC server, no
# renderer), so the fuzz build stays small. fuzz/run.sh runs them; docs/RELIABILITY.md.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): configure with the `fuzz` preset")
endif()

# The parsers of core/io and the track readers of client/, with what they call.
add_library(gaia_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/core/io/file_bytes.cc ${PROJECT_SOURCE_DIR}/core/io/npy.cc
  ${PROJECT_SOURCE_DIR}/core/io/npz.cc ${PROJECT_SOURCE_DIR}/core/io/ply.cc
  ${PROJECT_SOURCE_DIR}/core/io/splat.cc ${PROJECT_SOURCE_DIR}/core/head/flame_params_json.cc
  ${PROJECT_SOURCE_DIR}/core/head/flame_params.cc ${PROJECT_SOURCE_DIR}/core/render/gaussian_cloud.cc
  ${PROJECT_SOURCE_DIR}/core/render/camera.cc
  ${PROJECT_SOURCE_DIR}/client/track_file.cc ${PROJECT_SOURCE_DIR}/client/pose_fields.cc
  ${PROJECT_SOURCE_DIR}/client/track_npz.cc ${PROJECT_SOURCE_DIR}/client/track_jsonl.cc
  ${PROJECT_SOURCE_DIR}/client/track_csv.cc)
target_include_directories(gaia_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(gaia_fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined ${GAIA_ARCH_FLAGS})
target_link_libraries(gaia_fuzz_parsers
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::LIBZIP ZLIB::ZLIB gaia_warnings)

add_custom_target(gaia_fuzz)
function(gaia_fuzz_link target)
  target_link_libraries(${target} PRIVATE gaia_fuzz_parsers gaia_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(gaia_fuzz ${target})
endfunction()

# gaia_fuzz_parser(NAME HEADER CALL [SOURCES...]): the target fuzz_NAME feeds every input to CALL,
# an expression of `text` (std::string_view) or `bytes` (std::span<const uint8_t>) that returns an
# absl::Status[Or]; it must not crash, and an error must say what is wrong. SOURCES: the parser's
# own sources when gaia_fuzz_parsers lacks them.
function(gaia_fuzz_parser name header call)
  set(GAIA_FUZZ_HEADER ${header})
  set(GAIA_FUZZ_CALL ${call})
  configure_file(parser_fuzz.cc.in ${name}_fuzz.cc @ONLY)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_BINARY_DIR}/${name}_fuzz.cc ${ARGN})
  gaia_fuzz_link(fuzz_${name})
endfunction()

gaia_fuzz_parser(npy core/io/npy.h "ParseNpy(text)")
gaia_fuzz_parser(npz core/io/npz.h "ParseNpz(text)")
gaia_fuzz_parser(ply core/io/ply.h "ParseGaussianPly(text)")
gaia_fuzz_parser(splat core/io/splat.h "ParseSplat(text)")
gaia_fuzz_parser(flame_params_json core/head/flame_params_json.h "ParseFlameParamsJson(text)")
gaia_fuzz_parser(track_jsonl client/track_jsonl.h "client::ParseJsonlTrack(text)")
gaia_fuzz_parser(track_csv client/track_csv.h "client::ParseCsvTrack(text)")
gaia_fuzz_parser(render_set tools/render_set.h "ParseRenderSet(text)" ${PROJECT_SOURCE_DIR}/tools/render_set.cc)

# A track .npz all the way to frames (ParseNpz, then TrackFromNpz).
add_executable(fuzz_track_npz track_npz_fuzz.cc)
gaia_fuzz_link(fuzz_track_npz)

# Request validation: bytes as gaia.v1 requests, through server/proto_convert and
# common/flame_frame.
add_executable(fuzz_request request_fuzz.cc ${PROJECT_SOURCE_DIR}/server/proto_convert.cc
               ${PROJECT_SOURCE_DIR}/common/flame_frame.cc ${PROJECT_SOURCE_DIR}/core/generator/generator.cc
               ${PROJECT_SOURCE_DIR}/core/head/face_anchors.cc ${PROJECT_SOURCE_DIR}/server/identity_id.cc)
target_link_libraries(fuzz_request PRIVATE gaia_proto OpenSSL::Crypto)
gaia_fuzz_link(fuzz_request)

# Raw Gaussian buffers (GAUSSIANS_F32/F16 and GAUSSIANS_Q): static parts and frames.
add_executable(fuzz_gaussian_buffers gaussian_buffers_fuzz.cc ${PROJECT_SOURCE_DIR}/core/encode/gaussian_buffer.cc
               ${PROJECT_SOURCE_DIR}/core/encode/gaussian_quantized.cc ${PROJECT_SOURCE_DIR}/core/encode/delta_channels.cc
               ${PROJECT_SOURCE_DIR}/core/encode/zstd_frames.cc
               ${PROJECT_SOURCE_DIR}/core/encode/texel_prediction.cc ${PROJECT_SOURCE_DIR}/core/util/parallel.cc)
target_link_libraries(fuzz_gaussian_buffers PRIVATE PkgConfig::ZSTD)
gaia_fuzz_link(fuzz_gaussian_buffers)

# RIG (core/rig): static parts and frames.
add_executable(fuzz_rig rig_fuzz.cc ${PROJECT_SOURCE_DIR}/core/rig/rig_static.cc ${PROJECT_SOURCE_DIR}/core/rig/rig_frame.cc
               ${PROJECT_SOURCE_DIR}/core/uv/skinning_bindings.cc ${PROJECT_SOURCE_DIR}/core/head/lbs.cc
               ${PROJECT_SOURCE_DIR}/core/head/kinematics.cc ${PROJECT_SOURCE_DIR}/core/encode/delta_channels.cc
               ${PROJECT_SOURCE_DIR}/core/encode/zstd_frames.cc ${PROJECT_SOURCE_DIR}/core/encode/texel_prediction.cc
               ${PROJECT_SOURCE_DIR}/core/encode/gaussian_quantized.cc ${PROJECT_SOURCE_DIR}/core/encode/gaussian_buffer.cc
               ${PROJECT_SOURCE_DIR}/core/util/parallel.cc)
target_link_libraries(fuzz_rig PRIVATE PkgConfig::ZSTD)
gaia_fuzz_link(fuzz_rig)

# Weight files (safetensors): the header JSON, dtypes, shapes and offsets.
gaia_fuzz_parser(safetensors core/io/safetensors.h "ParseSafetensors(bytes)" ${PROJECT_SOURCE_DIR}/core/io/safetensors.cc)

# Face-model weights (tfjs manifest + shards, core/face/tfjs_weights): manifest, NUL, shard bytes.
add_executable(fuzz_tfjs_weights tfjs_weights_fuzz.cc ${PROJECT_SOURCE_DIR}/core/face/tfjs_weights.cc)
gaia_fuzz_link(fuzz_tfjs_weights)

# User photos: JPEG/PNG bytes → RGB8 through OpenImageIO from memory, with the default limits.
gaia_fuzz_parser(image_decode core/io/image_decode.h "DecodeImage(bytes)" ${PROJECT_SOURCE_DIR}/core/io/image_decode.cc)
target_link_libraries(fuzz_image_decode PRIVATE PkgConfig::OIIO)
