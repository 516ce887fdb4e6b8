/* railhopf's C ABI for compiled model plugins, version 3 (docs/plugins.md).
 *
 * A plugin exports a PyCapsule named "railhopf.model_v3" wrapping a pointer to a static
 * railhopf_model: the model's names (states, parameters with unit and check, outputs), declared
 * once, and its right-hand side. railhopf calls the right-hand side with a railhopf_host that gives
 * it railhopf's wheel-rail contact (the contact source the user chose: a table, a fit or a cone),
 * the wheelset forces, the creep laws and the suspension elements, so that a plugin composes the
 * shared physics instead of copying it. Plain C: a plugin needs neither pybind11 nor Eigen nor a
 * C++ compiler; include this header from railhopf's installed include directory
 * (python -c "import railhopf; print(railhopf.get_include())").
 *
 * Conventions and units are those of cpp/include/railhopf/wheelset.hpp and contact/source.hpp:
 * SI units; track frame x forward, y to the left rail, z up; contact angles positive when the
 * normal leans towards the track centre; roll positive lifting the left wheel.
 * Version 3 adds the track input: a model that declares its wheelsets' positions runs on track
 * irregularities (host->rail_input, host->wheelset_forces_on_track). Plugins of version 2
 * (capsule "railhopf.model_v2", a shorter railhopf_model) still load, on the ideal track only.
 * Functions returning int return 0 on success; a plugin's non-zero return stops the integration
 * with status model_error and the message set by host->fail (or the host's own message).
 */
#ifndef RAILHOPF_PLUGIN_H
#define RAILHOPF_PLUGIN_H

#ifdef __cplusplus
extern "C" {
#endif

#define RAILHOPF_PLUGIN_ABI 3
#define RAILHOPF_MODEL_CAPSULE "railhopf.model_v3"
#define RAILHOPF_MODEL_CAPSULE_V2 "railhopf.model_v2" /* version 2: loaded, without track input */

/* Contact of one wheel at the wheelset's lateral displacement (railhopf::contact::WheelContact). */
typedef struct {
  double radius;       /* rolling radius [m] */
  double angle;        /* contact angle [rad] */
  double position;     /* lateral position of the contact point from the wheelset centre [m] */
  double normal_force; /* static normal force [N] */
  double a, b;         /* contact-ellipse semi-axes, rolling direction and lateral [m] */
  double c11, c22, c23, c33; /* Kalker's coefficients [-] */
} railhopf_wheel_contact;

typedef struct {
  double y;    /* lateral displacement [m] */
  double roll; /* wheelset roll [rad]; NaN when the source does not know it */
  railhopf_wheel_contact left, right;
} railhopf_contact_state;

/* Forces of the rail on one wheel in the track frame (railhopf::WheelForces):
 * guiding force Y = Fy + Ny, wheel load Q = Nz + Fz. */
typedef struct {
  double Fx, Fy, Mz; /* creep forces [N] and spin moment [N m] */
  double Ny, Nz;     /* lateral and vertical components of the normal force [N] */
  double Fz;         /* vertical component of the lateral creep force [N] */
} railhopf_wheel_forces;

typedef struct {
  double Fy;          /* total lateral force on the wheelset [N] */
  double Mz;          /* total yaw moment about the wheelset centre [N m] */
  double roll;        /* wheelset roll [rad] (0 for a source without roll) */
  double roll_rate;   /* its rate [rad/s] */
  double spin;        /* deviation of the rotation speed from V / r0 used [rad/s] */
  double spin_torque; /* moment of the longitudinal creep forces about the axle [N m] */
  railhopf_wheel_forces left, right;
} railhopf_wheelset_forces;

/* The wheelset's rotation speed (railhopf::Spin): held at V / r0, free and quasi-static (the speed
 * at which the creep forces exert no moment about the axle), free and dynamic (V / r0 + a state). */
#define RAILHOPF_SPIN_HELD 0
#define RAILHOPF_SPIN_QUASI_STATIC 1
#define RAILHOPF_SPIN_DYNAMIC 2

/* The track irregularities under one wheelset at time t (railhopf::RailInput): values, time
 * derivatives (V d/ds) and second time derivatives of the alignment a [m] (to the left), the
 * vertical level z [m] (up), the cross level c [rad] (lifting the left rail) and the gauge
 * widening g [m] (each rail outwards by g/2). Units m, m/s, m/s^2; rad, rad/s, rad/s^2. */
typedef struct {
  double a, va, aa;
  double z, vz, az;
  double c, vc, ac;
  double g, vg, ag;
} railhopf_rail_input;

typedef struct { double f11, f12, f22, f33; } railhopf_creep_coefficients; /* [N, N m, N m^2, N] */
typedef struct { double Fx, Fy, Mz; } railhopf_creep_forces;               /* [N, N, N m] */

typedef struct railhopf_host railhopf_host;
struct railhopf_host {
  int abi;   /* RAILHOPF_PLUGIN_ABI of the railhopf that calls */
  double r0; /* centred rolling radius of the contact source [m]; 0 for models without contact */
  /* Contact of both wheels at lateral displacement y [m]; non-zero outside the source's range. */
  int (*contact)(const railhopf_host* host, double y, railhopf_contact_state* out);
  /* Wheel-rail forces on a wheelset at lateral displacement y [m], lateral velocity vy [m/s], yaw
   * psi [rad], yaw rate vpsi [rad/s] and speed V [m/s]: creepages, Kalker's linear creep (G: shear
   * modulus [Pa]), Shen-Hedrick-Elkins saturation if saturate (mu: adhesion), and the normal forces
   * (railhopf::wheelset_forces); spin_mode one of RAILHOPF_SPIN_*, spin [rad/s] the model's state
   * for RAILHOPF_SPIN_DYNAMIC (ignored otherwise). Non-zero outside the source's range or for an
   * unknown spin_mode. */
  int (*wheelset_forces)(const railhopf_host* host, double V, double y, double vy, double psi, double vpsi,
                         double G, double mu, int saturate, int spin_mode, double spin,
                         railhopf_wheelset_forces* out);
  /* Kalker's linear creep forces from longitudinal, lateral [-] and spin [1/m] creepages. */
  railhopf_creep_forces (*kalker_linear)(railhopf_creep_coefficients f, double xi_x, double xi_y, double xi_sp);
  /* Shen-Hedrick-Elkins saturation of linear creep forces at adhesion mu and normal force N [N]. */
  railhopf_creep_forces (*shen_hedrick_elkins)(railhopf_creep_forces linear, double mu, double N);
  double (*spring)(double k, double d); /* -k d [N] */
  double (*damper)(double c, double v); /* -c v [N] */
  /* Unloading damper: slope F0/v0 up to v0 [m/s], then F0 + c2 (|v| - v0) [N] */
  double (*saturating_damper)(double F0, double v0, double c2, double v);
  /* Report why the right-hand side fails (then return non-zero); the message reaches the user. */
  void (*fail)(const railhopf_host* host, const char* message);
  void* context; /* railhopf's own; do not touch */
  /* ABI 3. The track under wheelset n (0-based, in the order of the model's wheelset_positions)
   * at time t [s] and speed V [m/s], read at distance start + V t + (x_n - x_rear); all zero on
   * the ideal track. Non-zero outside the track or for an unknown wheelset. */
  int (*rail_input)(const railhopf_host* host, double t, double V, int wheelset, railhopf_rail_input* out);
  /* ABI 3. wheelset_forces of wheelset n on the track at time t: the rails shifted by the
   * alignment and the gauge, the track plane rolled by the cross level, the lateral creepage taken
   * relative to the rails (as railhopf's built-in models); on the ideal track, wheelset_forces. */
  int (*wheelset_forces_on_track)(const railhopf_host* host, double t, double V, int wheelset, double y, double vy,
                                  double psi, double vpsi, double G, double mu, int saturate, int spin_mode,
                                  double spin, railhopf_wheelset_forces* out);
};

/* One parameter: name, SI unit, meaning, and its check: "positive", "nonnegative", "flag" or "any". */
typedef struct {
  const char* name;
  const char* unit;
  const char* description;
  const char* check;
} railhopf_parameter;

typedef struct {
  int abi;                 /* RAILHOPF_PLUGIN_ABI the plugin was compiled against */
  const char* name;        /* registry key, e.g. "my-wheelset" */
  const char* description; /* one line */
  int n_states;
  const char* const* states; /* in the order of x */
  int n_parameters;
  const railhopf_parameter* parameters; /* in the order of p */
  int n_outputs;
  const char* const* outputs; /* names with units, e.g. "YL_N" */
  int n_coordinates;
  const char* const* coordinates; /* displacement states (mode shapes, ramps); 0: every state */
  int n_contact_coordinates;
  const char* const* contact_coordinates; /* states at which the contact source is evaluated */
  int uses_contact;               /* 1: the model needs a contact source (host->contact and friends) */
  /* dx = f(t, x; V) with parameters p; 0 on success. */
  int (*rhs)(const railhopf_host* host, double t, const double* x, double V, const double* p, double* dx);
  /* The n_outputs derived quantities at (t, x; V); may be NULL when n_outputs is 0. */
  int (*outputs_at)(const railhopf_host* host, double t, const double* x, double V, const double* p, double* out);
  /* ABI 3. Longitudinal positions of the wheelsets [m], forward positive, in the model's wheelset
   * order; n_wheelsets 0: the model takes no track input (the ideal track only). */
  int n_wheelsets;
  const double* wheelset_positions;
} railhopf_model;

#ifdef __cplusplus
}
#endif

#endif /* RAILHOPF_PLUGIN_H */
