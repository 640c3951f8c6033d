// gnclab.lqr_inner and gnclab.lqr_full through their C descriptors, as the host drives them.
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "harness.hpp"
#include "lib/lqr/parameters.hpp"

using namespace gnc::test;
using gnc::lqr::Model;
using gnc::lqr::TimeDomain;
using doctest::Approx;

namespace {

constexpr double hover_N = 0.588 * 9.81;  // thesis quad trim m g

const gnc_plugin_descriptor& inner = gnc_plugin_descriptor_LqrInner;
const gnc_plugin_descriptor& full = gnc_plugin_descriptor_LqrFull;

Eigen::MatrixXd digest_gain(Model model, TimeDomain domain = TimeDomain::continuous) {
  const bool is_full = model == Model::full;
  const int n = is_full ? 12 : 8;
  const Eigen::MatrixXd Q =
      Eigen::Map<const Eigen::VectorXd>(is_full ? gnc::lqr::full_q_diag : gnc::lqr::inner_q_diag, n)
          .asDiagonal();
  const Eigen::MatrixXd R =
      Eigen::Map<const Eigen::VectorXd>(is_full ? gnc::lqr::full_r_diag : gnc::lqr::inner_r_diag, 4)
          .asDiagonal();
  const gnc::lqr::LqrDesign d = gnc::lqr::design_lqr(thesis_quad(), model, domain, Q, R);
  REQUIRE_MESSAGE(d.error.empty(), d.error);
  return d.K;
}

float& field(gnc_state& s, int index) {
  float* const groups[] = {s.pos_I_m, s.euler_rad, s.vel_I_m_s, s.omega_B_rad_s};
  return groups[index / 3][index % 3];
}

// A state away from hover in every field, and a reference elsewhere: every gain entry matters.
gnc_state scattered(float scale) {
  gnc_state s{};
  for (int i = 0; i < GNC_STATE_COUNT; ++i) field(s, i) = scale * 0.01f * float((i * 7) % 11 - 5);
  return s;
}

// K (reference - state) in double, the model's state order; the yaw error is small here. The
// full model's horizontal errors are taken in the heading frame (rotated by -psi).
Eigen::Vector4d expected_feedback(const Eigen::MatrixXd& K, Model model, gnc_state state,
                                  gnc_state reference) {
  const auto fields = gnc::lqr::state_fields(model);
  Eigen::VectorXd error(fields.size());
  for (size_t k = 0; k < fields.size(); ++k)
    error(Eigen::Index(k)) = double(field(reference, fields[k])) - double(field(state, fields[k]));
  if (model == Model::full) {
    const double psi = state.euler_rad[2];
    const Eigen::Matrix2d R_HI{{std::cos(psi), std::sin(psi)}, {-std::sin(psi), std::cos(psi)}};
    error.segment<2>(GNC_STATE_X) = R_HI * error.segment<2>(GNC_STATE_X).eval();
    error.segment<2>(GNC_STATE_VX) = R_HI * error.segment<2>(GNC_STATE_VX).eval();
  }
  return K * error;
}

void check_command(const gnc_command& u, const Eigen::Vector4d& feedback) {
  CHECK(u.mode == GNC_COMMAND_WRENCH);
  // Float gains and arithmetic round at ~1e-7 relative; 1e-4 relative (and 1e-7 N m absolute
  // against cancellation) is well above that and well below any sign or gain-entry mistake.
  CHECK(u.thrust_N == Approx(hover_N + feedback(0)).epsilon(1e-5));
  for (int i = 0; i < 3; ++i)
    CHECK(u.moment_B_N_m[i] == Approx(feedback(1 + i)).epsilon(1e-4).scale(1e-3));
}

// The linearised hover dynamics (fly_linear_hover in tests/plugins/harness.hpp).
struct Flight {
  gnc_state final;
  float max_tilt_rad = 0.0f;
};

Flight fly(Instance& controller, gnc_state s, const gnc_state& reference, double duration_s) {
  Flight flight;
  flight.final = fly_linear_hover(controller, thesis_quad(), s, reference, duration_s,
                                  [&](double, const gnc_state& now) {
                                    flight.max_tilt_rad = std::max({flight.max_tilt_rad,
                                                                    std::abs(now.euler_rad[0]),
                                                                    std::abs(now.euler_rad[1])});
                                  });
  return flight;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("lqr: at the reference with zero error both plugins command hover trim and no moments") {
  for (const gnc_plugin_descriptor* d : {&inner, &full}) {
    INFO(d->id);
    Instance c(*d);
    REQUIRE_MESSAGE(c.ok(), c.error);
    gnc_state at = scattered(1.0f);
    const gnc_command u = c.control(0.0f, at, at);
    CHECK(u.mode == GNC_COMMAND_WRENCH);
    CHECK(u.thrust_N == Approx(hover_N));
    for (float moment : u.moment_B_N_m) CHECK(moment == 0.0f);
    CHECK(c.host.messages.empty());  // nothing to say about a design that works
    CHECK(c.host.signal_names.empty());
  }
}

TEST_CASE("lqr: being below the reference height increases thrust and above decreases it") {
  for (const gnc_plugin_descriptor* d : {&inner, &full}) {
    INFO(d->id);
    Instance c(*d);
    // Reference 1 m up (z = -1), vehicle at 0.5 m (z = -0.5): 0.5 m too low.
    CHECK(c.control(0.0f, hover_at(-0.5f), hover_at(-1.0f)).thrust_N > hover_N + 0.4);
    CHECK(c.control(0.0f, hover_at(-1.5f), hover_at(-1.0f)).thrust_N < hover_N - 0.4);
    gnc_state climbing = hover_at(-1.0f);
    climbing.vel_I_m_s[2] = -1.0f;  // climbing at 1 m/s: brake
    CHECK(c.control(0.0f, climbing, hover_at(-1.0f)).thrust_N < hover_N - 0.9);
  }
}

TEST_CASE("lqr: lqr_full asks nose down for +x (negative pitching moment) and roll right for +y") {
  Instance c(full);
  gnc_state reference = hover_at(-1.0f);
  reference.pos_I_m[0] = 1.0f;
  gnc_command u = c.control(0.0f, hover_at(-1.0f), reference);
  CHECK(u.moment_B_N_m[1] == Approx(-0.0042).epsilon(0.05));  // the thesis's pitch-row x entry
  CHECK(std::abs(u.moment_B_N_m[0]) < 1e-9f);  // the axes decouple, to rounding (~1e-18)
  CHECK(u.thrust_N == Approx(hover_N));
  reference = hover_at(-1.0f);
  reference.pos_I_m[1] = 1.0f;
  u = c.control(0.0f, hover_at(-1.0f), reference);
  CHECK(u.moment_B_N_m[0] == Approx(0.0041).epsilon(0.05));
  CHECK(std::abs(u.moment_B_N_m[1]) < 1e-9f);
}

TEST_CASE("lqr: the command is hover trim + K (reference - state) with the designed K") {
  for (Model model : {Model::inner, Model::full}) {
    const gnc_plugin_descriptor& d = model == Model::full ? full : inner;
    INFO(d.id);
    Instance c(d);
    const gnc_state state = scattered(1.0f), reference = scattered(-2.0f);
    check_command(c.control(0.0f, state, reference),
                  expected_feedback(digest_gain(model), model, state, reference));
  }
}

TEST_CASE("lqr: design = discrete flies the DARE gain at the vehicle's flight rate") {
  ParamValues p(full);
  p.set("design", "discrete");
  Instance c(full, p);
  REQUIRE_MESSAGE(c.ok(), c.error);
  const gnc_state state = scattered(1.0f), reference = scattered(-2.0f);
  check_command(c.control(0.0f, state, reference),
                expected_feedback(digest_gain(Model::full, TimeDomain::discrete), Model::full,
                                  state, reference));
}

TEST_CASE("lqr: weights = matrix with the digest's Q and R written out flies the same gain") {
  ParamValues p(inner);
  std::vector<double> q(64, 0.0), r(16, 0.0);
  for (int i = 0; i < 8; ++i) q[size_t(9 * i)] = gnc::lqr::inner_q_diag[i];
  for (int i = 0; i < 4; ++i) r[size_t(5 * i)] = gnc::lqr::inner_r_diag[i];
  p.set("weights", "matrix").set_matrix("q_matrix", q, 8, 8).set_matrix("r_matrix", r, 4, 4);
  Instance c(inner, p);
  REQUIRE_MESSAGE(c.ok(), c.error);
  const gnc_state state = scattered(1.0f), reference = scattered(-2.0f);
  check_command(c.control(0.0f, state, reference),
                expected_feedback(digest_gain(Model::inner), Model::inner, state, reference));
}

TEST_CASE("lqr: weights = gain flies k_matrix as given and an unstable one initialises with a warning") {
  std::vector<double> k(48, 0.0);
  k[GNC_STATE_Z] = -1.0;                   // thrust on z only: the attitude stays open loop
  ParamValues p(full);
  p.set("weights", "gain").set_matrix("k_matrix", k, 4, 12);
  Instance c(full, p);
  REQUIRE_MESSAGE(c.ok(), c.error);
  REQUIRE(c.host.messages.size() == 1);
  CHECK(c.host.messages[0].level == GNC_LOG_WARNING);
  CHECK(contains(c.host.messages[0].text, "k_matrix does not stabilise"));
  const gnc_command u = c.control(0.0f, hover_at(-0.5f), hover_at(-1.0f));
  CHECK(u.thrust_N == Approx(hover_N + 0.5));  // -1 * (-1 - (-0.5))
  CHECK(u.moment_B_N_m[1] == 0.0f);
}

TEST_CASE("lqr: a k_matrix of the wrong shape fails init naming the expected and given shapes") {
  ParamValues p(full);
  p.set("weights", "gain").set_matrix("k_matrix", std::vector<double>(32, 0.1), 4, 8);
  Instance c(full, p);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(c.error == "k_matrix (inputs x states) must be 4x12, got 4x8");
}

TEST_CASE("lqr: a selected matrix left at its all-zero default fails init") {
  ParamValues gain(full);
  gain.set("weights", "gain");
  Instance g(full, gain);
  CHECK(g.init_status == GNC_FAILED);
  CHECK(g.error == "weights = \"gain\" uses k_matrix, which is all zeros: set it");
  ParamValues matrix(inner);
  matrix.set("weights", "matrix");
  Instance m(inner, matrix);
  CHECK(m.init_status == GNC_FAILED);
  CHECK(m.error == "weights = \"matrix\" uses q_matrix, which is all zeros: set it");
}

TEST_CASE("lqr: a Q of the wrong size fails init") {
  ParamValues p(full);
  p.set("q_diag", std::vector<double>(gnc::lqr::inner_q_diag, gnc::lqr::inner_q_diag + 8));
  Instance c(full, p);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(c.error == "q_diag must have 12 entries (one per state), got 8");
  ParamValues m(inner);
  m.set("weights", "matrix").set_matrix("q_matrix", std::vector<double>(144, 1.0), 12, 12);
  Instance cm(inner, m);
  CHECK(cm.error == "q_matrix must be 8x8, got 12x12");
}

TEST_CASE("lqr: a negative R fails init naming the eigenvalue and its input") {
  ParamValues p(full);
  p.set("r_diag", {2.0, 200.0, -1.0, 200.0});
  Instance c(full, p);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(c.error ==
        "LQR from q_diag and r_diag: R must be positive definite: eigenvalue -1 at index 2");
}

TEST_CASE("lqr: a Q that does not weight x fails init: the design would let x drift") {
  std::vector<double> q(gnc::lqr::full_q_diag, gnc::lqr::full_q_diag + 12);
  q[GNC_STATE_X] = 0.0;
  ParamValues p(full);
  p.set("q_diag", q);
  Instance c(full, p);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(contains(c.error, "(Q, A) is not detectable"));
  CHECK(contains(c.error, "state index 0"));
}

TEST_CASE("lqr: a vehicle without weight fails init with a message") {
  gnc_vehicle massless = thesis_quad();
  massless.mass_kg = 0.0f;
  Instance c(inner, ParamValues(inner), massless);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(contains(c.error, "hover thrust"));
}

TEST_CASE("lqr: the yaw error wraps through +-180 deg") {
  Instance c(inner);
  gnc_state reference = hover_at(-1.0f), state = hover_at(-1.0f);
  reference.euler_rad[2] = 179.0f * deg;
  state.euler_rad[2] = -179.0f * deg;
  // 358 deg the long way, -2 deg the short way: a small negative yawing moment.
  const double k_psi = digest_gain(Model::inner)(3, 3);
  CHECK(c.control(0.0f, state, reference).moment_B_N_m[2] ==
        Approx(k_psi * -2.0 * deg).epsilon(1e-3));
}

TEST_CASE("lqr: lqr_inner tracks height and roll and pitch and yaw references like pid_inner") {
  Instance c(inner);
  gnc_state reference = hover_at(-1.5f);
  reference.euler_rad[0] = 5.0f * deg;
  reference.euler_rad[1] = -5.0f * deg;
  reference.euler_rad[2] = 30.0f * deg;
  const Flight f = fly(c, hover_at(-1.0f), reference, 10.0);
  // Slowest closed-loop mode ~1 rad/s: after 10 s every error is far below 1 %.
  CHECK(f.final.pos_I_m[2] == Approx(-1.5).epsilon(1e-3));
  for (int i = 0; i < 3; ++i) {
    INFO("angle " << i);
    CHECK(f.final.euler_rad[i] == Approx(reference.euler_rad[i]).epsilon(1e-3));
    CHECK(std::abs(f.final.omega_B_rad_s[i]) < 1e-3f);
  }
}

TEST_CASE("lqr: lqr_full flies the thesis quad 1 m in x and in y within the small-angle region") {
  for (int axis : {0, 1}) {
    INFO("axis " << axis);
    Instance c(full);
    gnc_state reference = hover_at(-1.0f);
    reference.pos_I_m[axis] = 1.0f;
    const Flight f = fly(c, hover_at(-1.0f), reference, 15.0);
    CHECK(f.final.pos_I_m[axis] == Approx(1.0).epsilon(0.01));
    CHECK(f.final.pos_I_m[2] == Approx(-1.0).epsilon(1e-3));
    CHECK(f.max_tilt_rad < 10.0f * deg);  // the thesis's linear-range limit
  }
}

TEST_CASE("lqr: reset keeps the designed gain (the controller has no other state)") {
  Instance c(full);
  const gnc_state state = scattered(1.0f), reference = scattered(-2.0f);
  const gnc_command first = c.control(0.0f, state, reference);
  c.reset();
  const gnc_command again = c.control(0.0f, state, reference);
  CHECK(std::memcmp(&first, &again, sizeof first) == 0);
}

TEST_CASE("lqr: the defaults are the digest's Q and R and gnc_lqr.so lists both plugins") {
  auto spec = [](const gnc_plugin_descriptor& d, const char* name) -> const gnc_param_spec& {
    for (uint32_t i = 0; i < d.param_count; ++i)
      if (std::strcmp(d.params[i].name, name) == 0) return d.params[i];
    FAIL("no parameter " << name);
    return d.params[0];
  };
  CHECK(spec(inner, "q_diag").default_array[0] == 0.3226);
  CHECK(spec(inner, "r_diag").default_array[1] == 10.0);
  CHECK(spec(full, "q_diag").default_array[2] == 1.7699);
  CHECK(spec(full, "r_diag").default_array[0] == 2.0);
  CHECK(spec(full, "k_matrix").rows == 4);
  CHECK(spec(full, "k_matrix").cols == 12);
  CHECK(spec(inner, "k_matrix").cols == 8);
  CHECK(std::string(spec(full, "weights").default_string) == "diagonal");

  const std::string path = std::string(GNCLAB_TEST_PLUGIN_DIR) + "/gnc_lqr.so";
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE_MESSAGE(library != nullptr, dlerror());
  const auto* entry = static_cast<const gnc_plugin_entry*>(dlsym(library, GNC_ENTRY_SYMBOL));
  REQUIRE(entry != nullptr);
  std::set<std::string> ids;
  for (uint32_t i = 0; i < entry->plugin_count(); ++i) ids.insert(entry->plugin_at(i)->id);
  CHECK(ids == std::set<std::string>{"gnclab.lqr_inner", "gnclab.lqr_full"});
  dlclose(library);
}
