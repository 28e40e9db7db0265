// Targets on the rig, per frame and zone (eq. 3.16–3.17, per zone as in eq. 3.30 without T_local):
//   Target[t][i] = s_z R_z (Track[t][i] - Neutral_track[i]) + Neutral_rig[i],  z = zone of point i.
// T acts on a displacement, so its translation drops out. Missing points stay NaN (and are excluded by the solver).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/similarity.h"
#include "core/zones.h"

namespace glissoir {

// track, targets: 3K by P; valid: K*P flags (valid[t * K + i]); transforms: one per zone.
void build_targets(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                   const Eigen::VectorXd& track_neutral, const Eigen::VectorXd& rig_neutral, const Zones& zones,
                   const std::vector<Similarity>& transforms, Eigen::MatrixXd* targets);

// The actor neutral's targets (neutral kActor, identity.h): Target = s R Track + t, the track carried into rig units
// by the take's one similarity, nothing subtracted (the actor's face is in the model: the identity offset); the
// per-frame head pose is solved with the sliders. track, targets: 3K by P; valid: K*P flags.
void build_actor_targets(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                         const Similarity& transform, Eigen::MatrixXd* targets);

}  // namespace glissoir
