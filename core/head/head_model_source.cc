#include "core/head/head_model_source.h"

#include "core/head/head_model_npz.h"
#include "core/head/procedural_head.h"
#include "core/util/status_macros.h"

namespace gaia {

absl::StatusOr<std::shared_ptr<const HeadModel>> LoadHeadModel(const std::string& spec) {
  if (spec == kProceduralHeadName) {
    // The process-wide instance; the aliasing shared_ptr owns nothing.
    return std::shared_ptr<const HeadModel>(std::shared_ptr<const HeadModel>(), &ProceduralHead());
  }
  ASSIGN_OR_RETURN(HeadModel model, LoadHeadModelNpz(spec));
  return std::make_shared<const HeadModel>(std::move(model));
}

}  // namespace gaia
