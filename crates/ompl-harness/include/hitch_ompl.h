/* C ABI of hitch-ompl-harness (crates/ompl-harness/src/ffi.rs): hitch's car
 * problems and certified collision checks for OMPL programs. Link with
 * -lhitch_ompl_harness (target/release/libhitch_ompl_harness.so, built by
 * `cargo build --release -p hitch-ompl-harness`).
 *
 * Poses are x, y, theta (metres, radians; rear-axle midpoint, heading).
 * Booleans are int 1/0. Every function accepts a null handle and answers
 * it as invalid. */
#ifndef HITCH_OMPL_H
#define HITCH_OMPL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct HitchOmplProblem HitchOmplProblem;

/* Loads the car problem of a scenario file; null on failure, with a
 * NUL-terminated message in err (err_len bytes; err may be null). */
HitchOmplProblem *hitch_ompl_load(const char *path, char *err, size_t err_len);
/* Releases a handle (null is ignored). */
void hitch_ompl_free(HitchOmplProblem *p);
/* Minimal turning radius R and clearance margin m (metres); -1 for null. */
double hitch_ompl_turning_radius(const HitchOmplProblem *p);
double hitch_ompl_margin(const HitchOmplProblem *p);
/* Write start / goal (3 doubles) and bounds x_min, y_min, x_max, y_max
 * (4 doubles); 1, or 0 (nothing written) for a null handle or out. */
int hitch_ompl_start(const HitchOmplProblem *p, double *out);
int hitch_ompl_goal(const HitchOmplProblem *p, double *out);
int hitch_ompl_bounds(const HitchOmplProblem *p, double *out);
/* 1 if the footprint at the pose keeps clearance >= m. */
int hitch_ompl_pose_valid(const HitchOmplProblem *p, double x, double y, double theta);
/* 1 if the Reeds-Shepp shortest path between the poses is certified by
 * hitch_world::check::check_path with margin m. */
int hitch_ompl_motion_valid(const HitchOmplProblem *p, double x0, double y0, double theta0,
                            double x1, double y1, double theta1);
/* Re-checks the path through n waypoints (3n doubles), consecutive ones
 * joined by Reeds-Shepp shortest paths: 1 valid, 0 not, -1 bad input
 * (null, n = 0, non-finite). Unless -1, writes the length and the cusps
 * (hitch's count; either pointer may be null). */
int hitch_ompl_check_path(const HitchOmplProblem *p, const double *poses, size_t n,
                          double *length, size_t *cusps);
/* Plans with hitch (method: a `hitch plan --method` name; time_limit in
 * seconds, <= 0 for none): 1 with length and cusps written (either pointer
 * may be null), 0 if no path, -1 for bad input. */
int hitch_ompl_plan(const HitchOmplProblem *p, const char *method, uint64_t seed,
                    double time_limit, double *length, size_t *cusps);

#ifdef __cplusplus
}
#endif

#endif
