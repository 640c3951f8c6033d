/* A complete controller plugin in C99 against the plain C ABI (gnclab/plugin_api.h): PD on height
 * and attitude around hover trim, as examples/hover_pd does with the C++ helper.
 *
 * It also shows how one source serves hosts of every minor: built with a 1.1 header it publishes
 * the host's ABI minor as the debug signal `host_abi_minor` when the host has the field (a 1.0
 * host has not: GNC_HAS_FIELD says so at run time); built with a 1.0 header it publishes 0. */
#include <gnclab/plugin_api.h>
#include <stddef.h>
#include <stdio.h>

typedef struct hover_pd {
  float trim_N, kp_height, kd_height, kp_attitude, kd_attitude;
  const gnc_host *host;
  int32_t minor_signal;
  float host_minor;
} hover_pd;

static const gnc_param_spec params[] = {
    {"kp_height", GNC_PARAM_REAL, "N/m", "Thrust per metre of height error", 2.0, NULL, NULL, 0, 0, 0, 0, 0.0, 100.0, NULL},
    {"kd_height", GNC_PARAM_REAL, "N s/m", "Thrust per m/s of climb rate error", 1.0, NULL, NULL, 0, 0, 0, 0, 0.0, 100.0, NULL},
    {"kp_attitude", GNC_PARAM_REAL, "N m/rad", "Moment per radian of attitude error", 0.1, NULL, NULL, 0, 0, 0, 0, 0.0, 10.0, NULL},
    {"kd_attitude", GNC_PARAM_REAL, "N m s/rad", "Moment per rad/s of body rate", 0.02, NULL, NULL, 0, 0, 0, 0, 0.0, 10.0, NULL},
};

static gnc_status init(void *instance, const gnc_param_value *p, const gnc_vehicle *vehicle,
                       const gnc_host *host, char *error, uint32_t error_size) {
  hover_pd *self = (hover_pd *)instance;
  if (vehicle->mass_kg <= 0.0f) {
    snprintf(error, error_size, "vehicle mass %g kg: expected > 0", (double)vehicle->mass_kg);
    return GNC_FAILED;
  }
  self->trim_N = vehicle->mass_kg * vehicle->gravity_m_s2;
  self->kp_height = (float)p[0].number;
  self->kd_height = (float)p[1].number;
  self->kp_attitude = (float)p[2].number;
  self->kd_attitude = (float)p[3].number;
  self->host = host;
  self->minor_signal = host->declare_signal(host->context, "host_abi_minor", "");
  self->host_minor = 0.0f;
#if GNC_ABI_MINOR >= 1
  if (GNC_HAS_FIELD(host, gnc_host, abi_minor)) self->host_minor = (float)host->abi_minor;
#endif
  return GNC_OK;
}

static void reset(void *instance) { (void)instance; }

static gnc_status step(void *instance, const gnc_context *context, const gnc_state *x,
                       const gnc_state *ref, gnc_command *u) {
  const hover_pd *self = (const hover_pd *)instance;
  int i;
  (void)context;
  /* z is down: a reference above the vehicle (ref z < z) needs more thrust. */
  u->thrust_N = self->trim_N + self->kp_height * (x->pos_I_m[2] - ref->pos_I_m[2]) +
                self->kd_height * x->vel_I_m_s[2];
  for (i = 0; i < 3; ++i)
    u->moment_B_N_m[i] = self->kp_attitude * (ref->euler_rad[i] - x->euler_rad[i]) -
                         self->kd_attitude * x->omega_B_rad_s[i];
  if (self->minor_signal >= 0) self->host->set_signal(self->host->context, self->minor_signal, self->host_minor);
  return GNC_OK;
}

static void fini(void *instance) { (void)instance; }

/* C99 has no _Alignof: the offset of a member placed after one char is its alignment. */
typedef struct { char c; hover_pd instance; } hover_pd_align;

static const gnc_plugin_descriptor descriptor = {
    sizeof(gnc_plugin_descriptor), "example.hover_pd_c", GNC_KIND_CONTROLLER, "Hover PD (C)", "1.0.0",
    "PD on height and attitude around hover trim, in C99", params, 4, 0,
    sizeof(hover_pd), offsetof(hover_pd_align, instance), init, reset, NULL, NULL, step, fini};

static uint32_t plugin_count(void) { return 1; }
static const gnc_plugin_descriptor *plugin_at(uint32_t index) { return index == 0 ? &descriptor : NULL; }

#ifdef GNC_PLUGIN_ENTRY
GNC_PLUGIN_ENTRY(plugin_count, plugin_at);
#else /* the 1.0 header, which had no GNC_PLUGIN_ENTRY */
__attribute__((visibility("default"))) const gnc_plugin_entry gnclab_plugin_entry = {
    GNC_ABI_MAJOR, GNC_ABI_MINOR, sizeof(gnc_plugin_entry), GNC_ABI_LAYOUT_INIT, plugin_count, plugin_at};
#endif
