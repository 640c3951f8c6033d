/*
 * gnclab plugin ABI: the one stable C interface between the gnclab host (simulator or firmware)
 * and Guidance, Estimator and Controller plugins.
 *
 * Compatibility rule: a host accepts a library when
 *     library.abi_major == host.abi_major  &&  library.abi_minor <= host.abi_minor.
 * A major bump changes or removes something; a minor bump only adds (new fields at the end of a
 * struct that carries its own struct_size or whose size gnc_abi_layout records, new enum
 * values, new param types). Published layouts never change within a major: the host knows the
 * size of every struct at every minor up to its own, checks each size the library was built
 * with (gnc_plugin_entry.layout) against that minor's, and fills and reads only what both sides
 * know. A plugin built at minor N runs on every host of minor >= N; to use a field of minor N
 * on an older host it tests GNC_HAS_FIELD first (gnc_host.abi_minor tells the host's minor).
 *
 * Minor 1 (gnclab 0.2) added: gnc_vehicle.rotor_spin, gnc_host.abi_minor and
 * gnc_host.report_mission, GNC_STATUS_FAILED, GNC_MAX_SIGNALS, GNC_PLUGIN_ENTRY. Minor 0 is
 * gnclab 0.1's (tests/abi/plugin_api_1_0 keeps it as published).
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
 *   [init]  called once per instance, before any step (on the board: at boot). May be slow
 *           (solve a Riccati equation) and may allocate working memory, which fini releases;
 *           the instance's own state lives in the instance memory the host gives it (the
 *           firmware places it in static storage).
 *   [rt]    called every flight-computer tick: never allocates, never blocks, never throws,
 *           returns in bounded time.
 * Lifetime: init, then any number of steps and resets, then fini exactly once (only after an
 * init that succeeded). Pointers the host passes (host, vehicle, params) stay valid from init to
 * fini; the per-step ones (context, state, sensors, reference, command) only during that call.
 * One instance is only ever called from one thread at a time; different instances may be
 * called from different threads. Every function pointer of a descriptor is required.
 */
#ifndef GNCLAB_PLUGIN_API_H
#define GNCLAB_PLUGIN_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GNC_ABI_MAJOR 1u
#define GNC_ABI_MINOR 1u

/* True when the struct at `s` (one with a struct_size) is long enough to hold `field`: a field
 * added in a later minor is read only when the other side was built with it. */
#define GNC_HAS_FIELD(s, type, field) \
  ((s)->struct_size >= (uint32_t)(offsetof(type, field) + sizeof(((type *)0)->field)))

/* The one symbol a plugin library exports: a `const gnc_plugin_entry`. */
#define GNC_ENTRY_SYMBOL "gnclab_plugin_entry"

/* ---------------------------------------------------------------------------------------------
 * Status codes. A step that returns GNC_FAILED stops the run; the plugin should first explain
 * why through gnc_host.log (level GNC_LOG_ERROR). Any value other than GNC_OK or GNC_WARNING
 * (42, -1) is a failure too: hosts test GNC_STATUS_FAILED.
 */
typedef int32_t gnc_status;
enum { GNC_OK = 0, GNC_WARNING = 1, GNC_FAILED = 2 };
#define GNC_STATUS_FAILED(status) ((status) != GNC_OK && (status) != GNC_WARNING)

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
  /* -- minor 1 -- */
  int32_t rotor_spin[4];   /* M1..M4, seen from above: GNC_SPIN_CW or GNC_SPIN_CCW. A rotor's drag
                            * torque on the airframe opposes its spin: a clockwise rotor yaws the
                            * airframe counter-clockwise from above, negative psi (z down), so
                            * tau_psi = -yaw_coeff_m * sum(rotor_spin[i] * T_i). */
} gnc_vehicle;

enum { GNC_SPIN_CW = 1, GNC_SPIN_CCW = -1 };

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

/* Debug signals: at most GNC_MAX_SIGNALS in one flight (the link's telemetry mask has 64 bits),
 * shared first come, first served in init order: guidance, the navigation chain in order, the
 * controller, the recovery controller. */
#define GNC_MAX_SIGNALS 64u

typedef struct gnc_host {
  uint32_t struct_size;
  void *context; /* opaque, passed back to every callback */
  /* [init, rt] A message from the plugin; the host keeps every level (the first messages of
   * each instance, then a count). In step, only to explain a warning or a failure. */
  void (*log)(void *context, gnc_log_level level, const char *message);
  /* [init only] Declares a named debug signal (logged and plotted every tick). The name follows
   * the parameter-name rule, [a-z][a-z0-9_]{0,31}; the unit is metadata beside it ("" for
   * none). Returns a handle of this instance's own (0, 1, ... in declaration order), or -1
   * when the host refuses it (a bad name, a second declaration, outside init, beyond
   * GNC_MAX_SIGNALS), with a warning saying why. */
  int32_t (*declare_signal)(void *context, const char *name, const char *unit);
  /* [rt] Sets one of this instance's signals for this tick. A handle it did not declare is
   * ignored (and reported once, with the count), so it never sets another plugin's signal. */
  void (*set_signal)(void *context, int32_t handle, float value);
  /* -- minor 1 (test GNC_HAS_FIELD(host, gnc_host, report_mission) before use) -- */
  uint32_t abi_minor; /* the host's ABI minor */
  /* [rt] Guidance: the mission's progress, on the tick it changes: `reached` of `total` goal
   * points (waypoints, setpoints) reached so far, `complete` 1 once the mission is done (its
   * last point reached and held as the plugin defines it), else 0. Metrics and compare's
   * mission success are this outcome where a guidance reports one. */
  void (*report_mission)(void *context, uint32_t reached, uint32_t total, int32_t complete);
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

/* sizeof of each struct as the library was compiled; the host refuses one that is not the
 * published size of the library's minor, naming the struct and both sizes. */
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

/* The library's one exported symbol, from C or C++: GNC_PLUGIN_ENTRY(count_fn, at_fn) defines
 * it with this header's version and layout and default visibility (build the rest hidden:
 * gnc_add_plugin() does). */
#define GNC_PLUGIN_ENTRY(plugin_count_fn, plugin_at_fn)                                        \
  __attribute__((visibility("default"))) const gnc_plugin_entry gnclab_plugin_entry = {        \
      GNC_ABI_MAJOR, GNC_ABI_MINOR, sizeof(gnc_plugin_entry), GNC_ABI_LAYOUT_INIT,             \
      plugin_count_fn, plugin_at_fn}

#ifdef __cplusplus
}
#endif

#endif /* GNCLAB_PLUGIN_API_H */
