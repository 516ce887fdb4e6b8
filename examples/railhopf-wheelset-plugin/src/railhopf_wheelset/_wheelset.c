/* A single wheelset on railhopf's wheel-rail contact, held by primary springs and dampers to a frame
 * that runs along the track at constant speed, through railhopf's C ABI version 3 (railhopf/plugin.h).
 * The same equations as railhopf's built-in model `wheelset` (docs/models/wheelset.md):
 *
 *   Mw y''    = Fy(contact) - 2 Kpy y - 2 Cpy y'
 *   Iwz psi'' = Mz(contact) - 2 dw^2 (Kpx psi + Cpx psi') - Iwy (V / r0 + om) roll'
 *   Iwy om'   = spin moment of the creep forces (spin = 2; om relaxes to 0 otherwise)
 *
 * with the wheel-rail forces Fy, Mz, the roll rate, the spin and r0 from railhopf
 * (host->wheelset_forces_on_track: on track irregularities when railhopf drives the model by a
 * track, `railhopf response`; the model declares its one wheelset at x = 0). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "railhopf/plugin.h"

enum { MW, IWY, IWZ, KPX, KPY, CPX, CPY, DW, G, MU, SATURATE, SPIN, N_PARAMETERS };

static const char* const STATES[] = {"y", "dy", "psi", "dpsi", "om"};
static const char* const COORDINATES[] = {"y", "psi"};
static const char* const CONTACT_COORDINATES[] = {"y"};
static const char* const OUTPUTS[] = {"YL_N", "QL_N", "YR_N", "QR_N"};
static const double WHEELSET_POSITIONS[] = {0.0};
static const railhopf_parameter PARAMETERS[N_PARAMETERS] = {
    {"Mw", "kg", "wheelset mass", "positive"},
    {"Iwy", "kg m^2", "wheelset pitch (spin) inertia", "nonnegative"},
    {"Iwz", "kg m^2", "wheelset yaw inertia", "positive"},
    {"Kpx", "N/m", "primary longitudinal stiffness per axle box", "nonnegative"},
    {"Kpy", "N/m", "primary lateral stiffness per axle box", "nonnegative"},
    {"Cpx", "N s/m", "primary longitudinal damping per axle box", "nonnegative"},
    {"Cpy", "N s/m", "primary lateral damping per axle box", "nonnegative"},
    {"dw", "m", "half lateral spacing of the primary suspension", "positive"},
    {"G", "Pa", "shear modulus of wheel and rail", "positive"},
    {"mu", "1", "adhesion coefficient", "positive"},
    {"saturate", "1", "1: Shen-Hedrick-Elkins saturation of the creep forces, 0: linear Kalker", "flag"},
    {"spin", "1", "rotation: 0 held at V/r0, 1 free quasi-static, 2 free dynamic", "nonnegative"},
};

/* dx and the wheel-rail forces w at time t [s], state x, speed V [m/s]. */
static int forces(const railhopf_host* h, double t, const double* x, double V, const double* p, double* dx,
                  railhopf_wheelset_forces* w) {
  const int spin = (int)p[SPIN];
  if (h->wheelset_forces_on_track(h, t, V, 0, x[0], x[1], x[2], x[3], p[G], p[MU], p[SATURATE] != 0.0, spin, x[4],
                                  w) != 0)
    return 1;
  const double Fpy = 2 * (h->spring(p[KPY], x[0]) + h->damper(p[CPY], x[1]));
  const double Mpz = 2 * p[DW] * (h->spring(p[KPX], p[DW] * x[2]) + h->damper(p[CPX], p[DW] * x[3]));
  dx[0] = x[1];
  dx[1] = (w->Fy + Fpy) / p[MW];
  dx[2] = x[3];
  dx[3] = (w->Mz + Mpz - p[IWY] * (V / h->r0 + w->spin) * w->roll_rate) / p[IWZ];
  dx[4] = spin == RAILHOPF_SPIN_DYNAMIC ? w->spin_torque / p[IWY] : -x[4] / 1.0; /* unused: relaxes in 1 s */
  return 0;
}

static int rhs(const railhopf_host* h, double t, const double* x, double V, const double* p, double* dx) {
  railhopf_wheelset_forces w;
  return forces(h, t, x, V, p, dx, &w);
}

static int outputs_at(const railhopf_host* h, double t, const double* x, double V, const double* p, double* out) {
  railhopf_wheelset_forces w;
  double dx[5];
  if (forces(h, t, x, V, p, dx, &w) != 0) return 1;
  out[0] = w.left.Fy + w.left.Ny;  /* guiding force Y [N] */
  out[1] = w.left.Nz + w.left.Fz;  /* wheel load Q [N] */
  out[2] = w.right.Fy + w.right.Ny;
  out[3] = w.right.Nz + w.right.Fz;
  return 0;
}

static const railhopf_model MODEL = {
    RAILHOPF_PLUGIN_ABI,
    "plugin-wheelset",
    "single wheelset on primary springs, railhopf's contact (example plugin in C)",
    5, STATES,
    N_PARAMETERS, PARAMETERS,
    4, OUTPUTS,
    2, COORDINATES,
    1, CONTACT_COORDINATES,
    1, /* uses contact */
    rhs,
    outputs_at,
    1, WHEELSET_POSITIONS,
};

static PyObject* model_capsule(PyObject* self, PyObject* args) {
  (void)self;
  (void)args;
  return PyCapsule_New((void*)&MODEL, RAILHOPF_MODEL_CAPSULE, NULL);
}

static PyMethodDef METHODS[] = {
    {"model_capsule", model_capsule, METH_NOARGS, "The railhopf_model of the wheelset (railhopf.model_v3)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef MODULE = {PyModuleDef_HEAD_INIT, "_wheelset", NULL, -1, METHODS};

PyMODINIT_FUNC PyInit__wheelset(void) { return PyModule_Create(&MODULE); }
