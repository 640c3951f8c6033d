/*
 * gnclab plugin ABI: the one stable C interface between the gnclab host (simulator or firmware)
 * and Guidance, Estimator and Controller plugins.
 *
 * Compatibility rule: a host accepts a library when
 *     library.abi_major == host.abi_major  &&  library.abi_minor <= host.abi_minor.
 * A major bump changes or removes something; a minor bump only adds (new fields at the end of a
 * struct that carries its own struct_size, new enum values, new param types). Published layouts
 * never change within a major. The host also checks every struct size the library was
 * compiled with (gnc_plugin_entry.layout) against its own.
 *
 * Conventions (binding, from the thesis): inertial frame I with x forward, y right, z down
 * (height = -z); body frame B at the centre of mass, x forward, y right, z down; Euler angles
 * roll phi, pitch theta, yaw psi in yaw-pitch-roll order, R_BI = Rx(phi) Ry(theta) Rz(psi).
 * Motors: M1 front-left, M2 front-right, M3 rear-right, M4 rear-left; M1 and M3 spin clockwise.
 * Every value is SI (m, s, rad, N, kg) unless its name says otherwise.
 *
 * Data crossing the boundary is float, the flight board's native precision, so one plugin
 * computes the same numbers in the simulator and on the board. Parameters are double: they are
 * consumed once, at init.
 *
 * Threading and real-time contract, per function:
 *   [init]  called once per instance, before any step; may allocate nothing the host does not
 *           give it (instance memory is the host's), may be slow (e.g. solve a Riccati equation).
 *   [rt]    called every flight-computer tick: never allocates, never blocks, never throws,
 *           returns in bounded time.
 * One instance is only ever called from one thread at a time.
 */
#ifndef GNCLAB_PLUGIN_API_H
#define GNCLAB_PLUGIN_API_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GNC_ABI_MAJOR 1u
#define GNC_ABI_MINOR 0u

/* The one symbol a plugin library exports: a `const gnc_plugin_entry`. */
#define GNC_ENTRY_SYMBOL "gnclab_plugin_entry"

/* ---------------------------------------------------------------------------------------------
 * Status codes. A step that returns GNC_FAILED stops the run; the plugin should first explain
 * why through gnc_host.log (level GNC_LOG_ERROR).
 */
typedef int32_t gnc_status;
enum { GNC_OK = 0, GNC_WARNING = 1, GNC_FAILED = 2 };

typedef int32_t gnc_kind;
enum { GNC_KIND_GUIDANCE = 1, GNC_KIND_ESTIMATOR = 2, GNC_KIND_CONTROLLER = 3 };

/* ---------------------------------------------------------------------------------------------
 * The 12-element state, also used for the reference. Contiguous floats in this order, so it can
 * be indexed with GNC_STATE_* (the order of the thesis's state vector).
 */
typedef struct gnc_state {
  float pos_I_m[3];       /* x, y, z (z down: height = -z) */
  float euler_rad[3];     /* phi, theta, psi, each wrapped to (-pi, pi] */
  float vel_I_m_s[3];     /* x_dot, y_dot, z_dot */
  float omega_B_rad_s[3]; /* body rates p, q, r (equal to the Euler rates at hover) */
} gnc_state;

enum {
  GNC_STATE_X = 0, GNC_STATE_Y, GNC_STATE_Z,
  GNC_STATE_PHI, GNC_STATE_THETA, GNC_STATE_PSI,
  GNC_STATE_VX, GNC_STATE_VY, GNC_STATE_VZ,
  GNC_STATE_P, GNC_STATE_Q, GNC_STATE_R,
  GNC_STATE_COUNT
};
#define GNC_STATE_BIT(index) (1u << (index))

/* ---------------------------------------------------------------------------------------------
 * Controller output. Thrust is absolute (hover trim included), along -z_B.
 */
typedef int32_t gnc_command_mode;
enum {
  GNC_COMMAND_WRENCH = 0, /* thrust_N + moment_B_N_m go through the mixer */
  GNC_COMMAND_MOTORS = 1  /* motor_thrust_N is sent to M1..M4 directly (saturation still applies) */
};

typedef struct gnc_command {
  gnc_command_mode mode;
  float thrust_N;          /* total thrust T */
  float moment_B_N_m[3];   /* tau_phi, tau_theta, tau_psi */
  float motor_thrust_N[4]; /* used when mode == GNC_COMMAND_MOTORS */
} gnc_command;

/* ---------------------------------------------------------------------------------------------
 * Sensor readings, held between sensor updates. `fresh` is 1 on the tick a new sample arrived;
 * `valid` is 0 when the sensor reports no usable value (e.g. ultrasonic out of range).
 */
typedef struct gnc_reading3 { float value[3]; uint8_t fresh; uint8_t valid; uint16_t reserved; } gnc_reading3;
typedef struct gnc_reading2 { float value[2]; uint8_t fresh; uint8_t valid; uint16_t reserved; } gnc_reading2;
typedef struct gnc_reading1 { float value;    uint8_t fresh; uint8_t valid; uint16_t reserved; } gnc_reading1;

typedef struct gnc_sensors {
  uint32_t struct_size;       /* sizeof(gnc_sensors) as the host built it */
  gnc_reading3 accel_B_m_s2;  /* specific force in body axes (reads -g on z at rest, z down) */
  gnc_reading3 gyro_B_rad_s;  /* body rates p, q, r */
  gnc_reading3 mag_B_uT;      /* magnetic field in body axes */
  gnc_reading1 baro_alt_m;    /* barometric altitude above the ground reference (up positive) */
  gnc_reading1 range_m;       /* ultrasonic range along body z; valid 0.02..4 m, else -1 */
  gnc_reading2 flow_B_m_s;    /* optical-flow lateral velocity, body x and y; valid above 0.08 m */
} gnc_sensors;

/* ---------------------------------------------------------------------------------------------
 * Per-step context.
 */
typedef struct gnc_context {
  uint32_t struct_size;
  uint32_t tick;   /* flight-computer tick, 0 on the first step */
  float time_s;    /* flight time of this tick */
  float dt_s;      /* time since this instance's previous step; the nominal period on its first
                    * step and on a controller's takeover from the other controller slot */
} gnc_context;

/* ---------------------------------------------------------------------------------------------
 * The vehicle, given at init.
 */
typedef struct gnc_vehicle {
  uint32_t struct_size;
  float mass_kg;
  float inertia_kg_m2[9];  /* row-major, body axes */
  float arm_x_m[4];        /* L_xi: distance of motor i from the body x axis */
  float arm_y_m[4];        /* L_yi: distance of motor i from the body y axis */
  float yaw_coeff_m;       /* c: rotor drag torque = c * thrust */
  float gravity_m_s2;
  float max_thrust_N[4];   /* per-motor saturation */
  float idle_thrust_N;     /* per-motor floor while armed */
  float flight_rate_hz;    /* nominal flight-computer rate */
} gnc_vehicle;

/* ---------------------------------------------------------------------------------------------
 * Parameters. A plugin declares its parameters once (gnc_param_spec); the host validates the
 * scenario against them and passes one gnc_param_value per spec, in spec order.
 */
typedef int32_t gnc_param_type;
enum {
  GNC_PARAM_REAL = 1,
  GNC_PARAM_INT = 2,
  GNC_PARAM_BOOL = 3,
  GNC_PARAM_STRING = 4,
  GNC_PARAM_REAL_ARRAY = 5, /* 1 x cols (cols 0 = any length >= 1) */
  GNC_PARAM_MATRIX = 6      /* rows x cols, row-major (0 = any count >= 1 in that dimension) */
};

typedef struct gnc_param_spec {
  const char *name;            /* [a-z0-9_]+, unique within the plugin */
  gnc_param_type type;
  const char *unit;            /* "" when dimensionless */
  const char *help;            /* one line */
  double default_number;       /* REAL, INT, BOOL (0/1) */
  const char *default_string;  /* STRING */
  const double *default_array; /* REAL_ARRAY, MATRIX, row-major, default_rows x default_cols */
  uint32_t default_rows, default_cols;
  uint32_t rows, cols;         /* required shape of REAL_ARRAY / MATRIX, 0 = free */
  double min_value, max_value; /* inclusive range of REAL, INT and every array element */
  const char *choices;         /* STRING: allowed values separated by '|', NULL = any */
} gnc_param_spec;

typedef struct gnc_param_value {
  double number;        /* REAL, INT, BOOL (0/1) */
  const char *string;   /* STRING */
  const double *array;  /* REAL_ARRAY, MATRIX, row-major */
  uint32_t rows, cols;
} gnc_param_value;

/* ---------------------------------------------------------------------------------------------
 * Host services, valid from init to fini.
 */
typedef int32_t gnc_log_level;
enum { GNC_LOG_INFO = 0, GNC_LOG_WARNING = 1, GNC_LOG_ERROR = 2 };

typedef struct gnc_host {
  uint32_t struct_size;
  void *context; /* opaque, passed back to every callback */
  /* [init, rt] A message from the plugin. In step, only to explain a warning or a failure. */
  void (*log)(void *context, gnc_log_level level, const char *message);
  /* [init] Declares a named debug signal (logged and plotted every tick); returns its handle,
   * or -1 when the host refuses it (e.g. too many signals). */
  int32_t (*declare_signal)(void *context, const char *name, const char *unit);
  /* [rt] Sets a declared signal's value for this tick. */
  void (*set_signal)(void *context, int32_t handle, float value);
} gnc_host;

/* ---------------------------------------------------------------------------------------------
 * A plugin. Exactly one of the three step functions is set, the one of its kind.
 */
typedef struct gnc_plugin_descriptor {
  uint32_t struct_size;
  const char *id;          /* stable, e.g. "thesis.pid_inner" */
  gnc_kind kind;
  const char *name;        /* human-readable */
  const char *version;     /* the plugin's own version, e.g. "1.2.0" */
  const char *description; /* one line */
  const gnc_param_spec *params;
  uint32_t param_count;
  uint32_t writes_state;   /* estimators: GNC_STATE_BIT set of the fields step writes */
  uint32_t instance_size;  /* bytes of instance memory the host provides ... */
  uint32_t instance_align; /* ... at this alignment */

  /* [init] Prepares `instance` from the params (param_count values, spec order). On failure
   * writes a one-line, NUL-terminated reason into error (error_size bytes) and returns
   * GNC_FAILED; the host then does not call fini. */
  gnc_status (*init)(void *instance, const gnc_param_value *params, const gnc_vehicle *vehicle,
                     const gnc_host *host, char *error, uint32_t error_size);
  /* [rt] Back to the state right after init. The flight core calls it on a controller taking
   * over from the other controller slot (recovery_controller entering recovery, controller
   * resuming after it) just before that controller's step. */
  void (*reset)(void *instance);
  /* [rt] Guidance: the reference for this tick from the fed-back state. */
  gnc_status (*guidance_step)(void *instance, const gnc_context *context, const gnc_state *state,
                              gnc_state *reference);
  /* [rt] Estimator: updates the fields of `estimate` it declares in writes_state; it sees what
   * earlier estimators in the navigation chain wrote this tick. */
  gnc_status (*estimator_step)(void *instance, const gnc_context *context,
                               const gnc_sensors *sensors, gnc_state *estimate);
  /* [rt] Controller: the command for this tick. */
  gnc_status (*controller_step)(void *instance, const gnc_context *context, const gnc_state *state,
                                const gnc_state *reference, gnc_command *command);
  /* [init] Releases what init acquired. */
  void (*fini)(void *instance);
} gnc_plugin_descriptor;

/* sizeof of each struct as the library was compiled; the host refuses a mismatch. */
typedef struct gnc_abi_layout {
  uint32_t state, command, sensors, context, vehicle, param_spec, param_value, host, descriptor;
} gnc_abi_layout;

#define GNC_ABI_LAYOUT_INIT                                                                   \
  { sizeof(gnc_state), sizeof(gnc_command), sizeof(gnc_sensors), sizeof(gnc_context),         \
    sizeof(gnc_vehicle), sizeof(gnc_param_spec), sizeof(gnc_param_value), sizeof(gnc_host),   \
    sizeof(gnc_plugin_descriptor) }

typedef struct gnc_plugin_entry {
  uint32_t abi_major; /* first two fields never move: the host reads them before anything else */
  uint32_t abi_minor;
  uint32_t struct_size;
  gnc_abi_layout layout;
  /* [init] Number of plugins in the library, and the one at index (0 <= index < count). */
  uint32_t (*plugin_count)(void);
  const gnc_plugin_descriptor *(*plugin_at)(uint32_t index);
} gnc_plugin_entry;

#ifdef __cplusplus
}
#endif

#endif /* GNCLAB_PLUGIN_API_H */
