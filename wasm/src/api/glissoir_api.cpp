#include "api/glissoir_api.h"

#include <Eigen/Core>

#include "core/similarity.h"

using glissoir::Similarity;
using glissoir::SimilarityOptions;
using glissoir::SimilarityStatus;

extern "C" {

const char* gl_version(void) { return GLISSOIR_VERSION; }

#define GL_STR2(x) #x
#define GL_STR(x) GL_STR2(x)
const char* gl_build_info(void) {
  return GLISSOIR_BUILD " eigen-" GL_STR(EIGEN_WORLD_VERSION) "." GL_STR(EIGEN_MAJOR_VERSION) "." GL_STR(
      EIGEN_MINOR_VERSION);
}

int gl_fit_similarity(const double* src, const double* dst, const double* weights, int k, int allow_scale,
                      double* out) {
  if (k < 0) return 1;
  const Eigen::Map<const Eigen::Matrix3Xd> src_m(src, 3, k);
  const Eigen::Map<const Eigen::Matrix3Xd> dst_m(dst, 3, k);
  Eigen::VectorXd w = weights ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(weights, k)) : Eigen::VectorXd();
  SimilarityOptions options;
  options.allow_scale = allow_scale != 0;
  Similarity fit;
  const SimilarityStatus status = glissoir::fit_similarity(src_m, dst_m, w, options, &fit);
  if (status != SimilarityStatus::kOk) return static_cast<int>(status);
  Eigen::Map<Eigen::Matrix3d> rotation_out(out);
  rotation_out = fit.rotation;
  out[9] = fit.scale;
  Eigen::Map<Eigen::Vector3d> translation_out(out + 10);
  translation_out = fit.translation;
  return 0;
}

}  // extern "C"
