// The C ABI of the Glissoir solver: the only surface the WASM module exports (list in exports.txt), also linked
// natively by the tests and the benchmark. Bulk data crosses as caller-allocated flat arrays; nothing throws.
//
// Layout conventions: a 3 x K point matrix is K consecutive (x, y, z) triples (column-major, Eigen's default).
// A performance is frame-major float32: frame t, point i, axis a at [(t K + i) 3 + a]; NaN marks a missing point.
// Curves are slider-major doubles: slider j, frame t at [j P + t].
// Every gl_session_* function returning int returns a status: 0 = ok, otherwise the code of core/status.h
// (1 rig space, 2 performance, 3 zones, 4 not ready, 5 argument, 6 numerical), with the message in
// gl_session_error() (the queries too: curves before a take is "curves: set the performance first"). Nothing is
// written to outputs on error. A null array the call needs is refused (5, "curves: out is null"), and so are counts
// whose sizes overflow an int (3 k p take values, 6 k n state coordinates, a frame range's end), before any read.
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

// Semantic version of the solver core, e.g. "0.1.0". Static storage.
const char* gl_version(void);
// Build description, e.g. "wasm32-emscripten-Release". Static storage.
const char* gl_build_info(void);

// Similarity Procrustes of src onto dst (K points each, 3K doubles; weights: K doubles or null for all ones).
// Writes out[0..8] = R (column-major), out[9] = s, out[10..12] = t. Returns 0 on success, 1 if fewer than 3
// points, 2 if degenerate (collinear), 5 if src, dst or out is null, 6 if the fit is not finite (NaN / Inf
// points, or coordinates so large their squares overflow).
int gl_fit_similarity(const double* src, const double* dst, const double* weights, int k, int allow_scale,
                      double* out);

typedef struct gl_session gl_session;

// A new empty session (owned by the caller: gl_session_destroy). Null only if out of memory.
gl_session* gl_session_create(void);
void gl_session_destroy(gl_session* s);
// Message of the last failed call ("" if none). Owned by the session, valid until the next call.
const char* gl_session_error(const gl_session* s);
// Warnings accumulated since the performance was set (held frames), one per line. Owned by the session.
const char* gl_session_warnings(const gl_session* s);

// The rig space {A, B} (web/src/domain/rig-space.ts): k points, n sliders; state_offsets: n + 1 ints;
// state_values: state_offsets[n] doubles (strictly increasing per slider); state_positions: 3k per state;
// neutral: 3k; rest_values: n (each one of its slider's states). Resets the performance and the solve.
int gl_session_set_rig_space(gl_session* s, int k, int n, const int* state_offsets, const double* state_values,
                             const double* state_positions, const double* neutral, const double* rest_values);
// Zones of the k points: point_zone: k ints in [0, zone_count); names: zone names joined by '\n' (or null);
// weights: zone_count doubles (or null for all 1). Without a call, one zone holds every point.
int gl_session_set_zones(gl_session* s, int zone_count, const int* point_zone, const char* names,
                         const double* weights);
// The tracked points: k points (must equal the rig space's), p frames, positions 3kp floats frame-major.
int gl_session_set_performance(gl_session* s, int k, int p, const float* positions);
// Neutral and alignment (thesis §3.3.1): method 0 mean, 1 mean-zones, 2 rbf, 3 rbf-zones; 4 actor (beyond the
// thesis, core/identity.h: the rig's own neutral mapped into the track's space, the actor's face estimated as an
// identity offset by gl_session_estimate_identity). Builds the targets
// (eq. 3.17) and resets the curves to the rest values.
int gl_session_estimate_neutral(gl_session* s, int method);
// Neutral results: track_neutral 3k doubles; transforms zone_count x 13 doubles (R column-major, s, t);
// info 4 doubles: iterations, final distance (rig units), RBF width of the first group (0 for mean methods),
// zone count. Any output may be null.
int gl_session_neutral(const gl_session* s, double* track_neutral, double* transforms, double* info);
// Solve settings. method 0 fast, 1 reference; realign_every 0 = never; smoothness (fast only, dimensionless; < 0 =
// automatic, from the tracking noise gl_session_estimate_identity measures), sparsity >= 0 (fast only,
// dimensionless); realign_mode 0 = one transform per frame for the whole face, 1 = per zone (the thesis),
// 2 = whole face then per zone (the default is 0, README "Benchmark" says why); per-zone bounds: scale within [1/zone_max_scale, zone_max_scale],
// rotation up to zone_max_degrees, centroid shift up to zone_max_shift x the face's RMS radius;
// max_iterations: fast, per frame.
int gl_session_set_solve_options(gl_session* s, int method, int realign_every, double smoothness, double sparsity,
                                 int realign_mode, double zone_max_scale, double zone_max_degrees,
                                 double zone_max_shift, int max_iterations);
// Reference method settings: epsilon (Algorithm 1, 0.005), gamma (Algorithm 2, <= 0 means 10 / Z),
// max_iterations (a cap, 2000 by default), monotone (0 = exactly as the thesis; 1 = a step that Algorithm 1
// could not make lower the energy is skipped and lambda quartered; core/reference_solver.h says why).
int gl_session_set_reference_options(gl_session* s, double epsilon, double gamma, int max_iterations, int monotone);
// Fast method on frames [first, first + count), warm-started from frame first - 1 when solved. Call in chunks.
int gl_session_solve_range(gl_session* s, int first, int count);
// Two-sided smoothing (core/session.h): re-solves frames [first, first + count), backward when backward != 0, each
// against both its neighbours, each move scaled by relaxation in (0, 2). After solve_range has solved them; a no-op
// without smoothness. Call in chunks.
int gl_session_smooth_sweep(gl_session* s, int first, int count, int backward, double relaxation);
// The smoothness the fast solve uses now: the option, or the automatic one (0 until an identity estimate).
double gl_session_smoothness(const gl_session* s);
// Neutral refinement (beyond the thesis; core/session.h): after a fast solve of every frame, moves the actor's
// neutral by the solve's mean residual and rebuilds the targets; solve again afterwards. *shift = RMS move.
int gl_session_refine_neutral(gl_session* s, double* shift);
// Reference method on the block [first, first + count) (one energy for the block, as in the thesis), then
// up to n iterations per call; *done = 1 once the stopping rule held.
// The actor's identity offset (core/identity.h), after neutral 4 (actor) and the solve options: mode 0 none (the
// rig's own neutral), 1 residual, 2 envelope, 3 smooth, 4 auto, 6 rest (each zone's rest frames found in the take);
// rounds >= 0; max_sample_frames >= 1 (frames solved
// per round); quantile in [0, 0.5) (a slider's robust minimum); smooth_width > 0 (x the face's RMS radius); a
// negative value for any of these four keeps its default (core/identity.h: 8, 250, 0.02, 0.35);
// neutral_first..neutral_last: frames the user marked neutral, or -1 -1 (with mode 4 their shape is taken as it is,
// reported as mode 5 neutral-frames; another mode refines it by residual rounds). out (12 doubles or null): the mode
// that ran, sample frames, rounds, RMS offset (rig units), sample energy on the rig's neutral and with the offset, the
// RMS residual per coordinate (rig units), the share of the observability prior applied, the automatic smoothness,
// the tracking noise it follows (the residual's frame-to-frame change per coordinate, rig units), what the model
// misses of the actor (the residual less that noise, rig units), the visibility threshold the solve applies.
// Solve the take again afterwards.
int gl_session_estimate_identity(gl_session* s, int mode, int rounds, int max_sample_frames, double quantile,
                                 double smooth_width, int neutral_first, int neutral_last, double* out);
// The identity offset now, 3k doubles (zeros before any estimate).
int gl_session_identity_offset(const gl_session* s, double* out);
// Where the last estimate took each zone's rest (identity mode rest): 2 doubles per zone in the zones' order, the
// first and last frame of the run taken as its rest, -1 and -1 for a zone without one (every zone in another mode).
// Writes at most `zones` zones (out holds 2 * zones doubles) and returns an error if the session has another count.
int gl_session_identity_rest_frames(const gl_session* s, int zones, double* out);
// Sliders the map barely sees get a prior toward rest (core/observability.h): the visibility threshold, a fraction
// of the face's RMS radius, 0 = no prior. Default 0.002 (kDefaultMinVisibility); the actor's identity estimate
// raises it to what the model misses of the actor.
int gl_session_set_prior_options(gl_session* s, double min_visibility);
// The take's points are in one camera's frame, at the origin (1; 0: not): the fast solve weighs each residual's
// component along the camera's viewing direction by depth_weight (in (0, 1]; 1: isotropic). After set_performance.
int gl_session_set_camera(gl_session* s, int present, double depth_weight);
// Robust points (core/fast_solver.h, docs/solver.md "Robust points"): on (1, the default) the fast solve with the
// actor neutral down-weights each point far off its fit beyond the take's measured tracking noise (IRLS); 0: least
// squares on every point, the thesis'.
int gl_session_set_robust(gl_session* s, int on);
// A re-solve of a frame from its own solution (the smoothing sweeps, the live stream's anchored solve) starts from
// that solution's pose and robust weights (1, the default); 0: from the frame before's pose and weights 1, the path
// before (core/session.h SolveOptions::warm_resolve), kept so the benchmark measures both in one run.
int gl_session_set_warm_resolve(gl_session* s, int on);
// How the smoothness weighs the change between frames (core/temporal.h): 0 one weight for every slider (global),
// 1 per direction, measured from the take (directional: the first pass solves each frame alone, then
// gl_session_smooth_take fits the model and smooths, then the sweeps), 2 one full process covariance of the
// sliders fitted by EM (coupled, core/temporal.h T12; the same passes).
int gl_session_set_temporal(gl_session* s, int model);
// The directional model's step, after the whole take's first pass and before the sweeps (a no-op otherwise).
int gl_session_smooth_take(gl_session* s);
// The model the last smooth_take fitted: out[0] 1 if the directional model applies, out[1] its directions, then
// the smoothing reach in frames of its least, median and most smoothed direction (5 doubles; zeros before one).
int gl_session_temporal_model(const gl_session* s, double* out);
// The residual norm per point beyond which the fast solve down-weights a point now (rig units; 0: off, until an
// identity estimate measures the noise, or on a clean take).
double gl_session_robust_scale(const gl_session* s);
// Per frame, the points the fast solve rejected (robust weight under 0.5): p ints into out (0 where unsolved).
int gl_session_rejected_points(const gl_session* s, int* out);
// Per slider, its visibility with the current map and zone weights (core/observability.h), n doubles, then the
// threshold in use, then each slider's peak point motion over its range (/ the face's RMS radius), then per slider
// 1 where the prior holds it (Observability::unseen), else 0: 3n + 1 doubles.
int gl_session_slider_visibility(gl_session* s, double* out);
// Live (core/session.h stream_begin, core/temporal.h T10-T11): after the neutral, the identity and the solve options
// on the frames set as the performance (the actor's neutral capture), starts a streaming solve. rolling_identity: 1
// re-estimates the actor's identity on the stream's own frames as they come (core/session.h stream_begin), inside the
// frame that triggers it; 2 the same off the frame path (StreamOptions::identity_off_path: the frame requests it, the
// caller estimates it, e.g. on another session in another thread, and applies it); 0 keeps the capture's; a captured
// neutral (marked neutral frames) is kept either way.
int gl_session_stream_begin(gl_session* s, int rolling_identity);
// The rolling identity off the frame path: the requested sample's frames (0: none pending), then its 3k x frames
// positions (frame-major, NaN = missing); an estimate's size (3k offset, then each neutral transform's scale); the
// estimate on a sample, on any session begun on the same capture with the same settings (the stream unchanged);
// and the estimate handed back to the streaming session, blended in from its next frame.
int gl_session_stream_identity_request_frames(const gl_session* s);
int gl_session_stream_identity_request(gl_session* s, double* out);
int gl_session_stream_identity_estimate_size(const gl_session* s);
int gl_session_stream_estimate_identity(gl_session* s, const double* sample, int frames, double* out);
int gl_session_stream_apply_identity(gl_session* s, const double* estimate);
// One new frame: positions 3k floats (NaN = missing) in the performance's space. out: n sliders, then the head
// rotation (x, y, z, w), then 7 values: held (1/0), filtered by the directional model (1/0), the realigned energy,
// the rejected points, the bounded solves, the model's fits so far, the rolling identity's re-estimates so far, 1
// when this frame requested a re-estimate off the frame path (n + 12 doubles).
int gl_session_stream_frame(gl_session* s, const float* positions, double* out);
int gl_session_reference_begin(gl_session* s, int first, int count);
int gl_session_reference_iterate(gl_session* s, int n, int* done);

int gl_session_point_count(const gl_session* s);
int gl_session_slider_count(const gl_session* s);
int gl_session_frame_count(const gl_session* s);
// Automatic curves, n x p doubles: slider-major ([j p + t]) or, with frame_major != 0, frame-major ([t n + j], the
// order the core keeps them in, so no transposition: what the app's timeline reads).
int gl_session_curves(const gl_session* s, double* out, int frame_major);
// Curves with the corrections blended in (clamped to the ranges), n x p in the same two orders; mask: p doubles or
// null.
int gl_session_blended_curves(const gl_session* s, double* out, double* mask, int frame_major);
// Per frame, the actor's head rotation relative to the neutral (the inverse of the whole-face alignment), a unit
// quaternion x, y, z, w in rig space: 4 x p doubles, frame-major ([4 t + c]); identity where a frame has no pose.
int gl_session_head_rotations(const gl_session* s, double* out);
// Per-frame energies, 2 x p doubles: [0, p) against the fixed target, [p, 2p) against the realigned one.
int gl_session_frame_energies(const gl_session* s, double* out);
// Summary, 6 doubles: energy fixed, energy realigned, frames solved, held frames, iterations, energy evaluations.
int gl_session_summary(const gl_session* s, double* out);
// Target points of a frame (eq. 3.17), 3k doubles (NaN where missing).
int gl_session_targets(const gl_session* s, int frame, double* out);
// f(S) of eq. 3.5 for slider values (n doubles) -> out (3k doubles).
int gl_session_evaluate(const gl_session* s, const double* sliders, double* out);

// Correction keyframes (thesis §3.4). threshold in (0, 1], width_frames >= 0, radius_scale > 0.
int gl_session_set_correction_options(gl_session* s, double threshold, double width_frames, double radius_scale);
// How the keys reach similar frames (core/corrections.h): 0 = blend, the thesis' (their values replace the solve),
// 1 = offset, the default (their corrections, key values - solve at the key, are added to each frame's own solve).
// The mode is kept by gl_session_set_correction_options.
int gl_session_set_correction_mode(gl_session* s, int mode);
// Adds or replaces the correction at frame (values: n doubles).
int gl_session_set_correction(gl_session* s, int frame, const double* values);
int gl_session_remove_correction(gl_session* s, int frame);
int gl_session_clear_corrections(gl_session* s);
int gl_session_correction_count(const gl_session* s);
// A checksum of the corrections' frames and values (an integer below 2^53; 0 without keys): two sessions with the
// same keys give the same, whatever the order the keys were set in.
double gl_session_correction_checksum(const gl_session* s);
// Correction `index` (0 .. count-1): its frame into *frame, and reached[t] = 1 where the key reaches frame t
// (phi_k(t) >= threshold), else 0 (p bytes).
int gl_session_correction_reach(gl_session* s, int index, int* frame, unsigned char* reached);
// Keys that teach (core/teach.h), after a fast solve of the whole take: mode 0 = off, 1 = points, 2 = sliders,
// 3 = reach (the face at every frame, the edited expression where the frames look like the key), 4 = split (reach,
// the edit first split into the actor's face — the sliders the key frame holds at the take's rest — and the expression);
// prior_weight >= 0 (< 0 keeps the core's default). out (5 doubles, may be null): keys that taught, RMS change of
// the offset, RMS fit at the key frames before and after, and 1 when the take must be re-solved with
// gl_session_resolve_range (and the smoothing sweeps), 0 when the solve the keys teach from was restored exactly.
int gl_session_teach(gl_session* s, int mode, double prior_weight, double* out);
// The reach and split methods' (modes 3, 4) settings for the gl_session_teach calls after: the frames either side of a key whose
// residuals it averages (0..1000; default kTeachNeighbours) and the share of the artist's edit by which the actor's
// version of the expression may differ from the rig's (>= 0; default kTeachExpressionShare; core/teach.h).
int gl_session_set_teach_reach(gl_session* s, int neighbours, double expression_share);
// After gl_session_teach: the fast solve of [first, first + count) again, each frame from its own current sliders.
int gl_session_resolve_range(gl_session* s, int first, int count);
// The part of the take the next re-solve calls work on (core/session.h set_resolve_part): neighbours outside it are
// read from the solve the keys teach from, so parts re-solved by separate sessions give what one session gives
// part by part. count 0: no part.
int gl_session_set_resolve_part(gl_session* s, int first, int count);
// Doubles per frame of gl_session_frame_state: n sliders, 12 pose values, 2 energies, the rejected points.
int gl_session_frame_state_size(const gl_session* s);
// Frames [first, first + count) into out (count x frame_state_size doubles), and back (after teach), with the
// iterations the other session spent on them.
int gl_session_frame_state(gl_session* s, int first, int count, double* out);
int gl_session_set_frame_state(gl_session* s, int first, int count, const double* in, double iterations);
// Per frame (p doubles into out), the RMS distance per point between the rigidly aligned target and the model at the
// automatic curves (blended = 0) or the curves with the corrections blended in (1); NaN for frames under 3 points.
int gl_session_fit_residuals(gl_session* s, int blended, double* out);

#ifdef __cplusplus
}
#endif
