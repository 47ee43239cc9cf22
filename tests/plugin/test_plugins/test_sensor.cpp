// One small sensor source, compiled into several deliberately broken (or
// oddly named) plugins by tests/plugin/CMakeLists.txt. Switches:
//   TEST_PLUGIN_NAME          the name the descriptor declares (required)
//   TEST_SENSOR_THROWS        configure() throws: std::runtime_error("boom"), or a
//                             ConfigError when the params hold `config_error: true`
//   TEST_KIND_LIE             the descriptor says "policy" but the class is a Sensor
//   TEST_UNKNOWN_KIND         the descriptor says "teleporter", no kind of qplan's
//   TEST_NULL_DESCRIPTOR      qplan_plugin_descriptor() returns nullptr
//   TEST_SENSOR_ROLES         declares the roles grid_env needs: feature 0 is an
//                             obstacle distance (range 1), feature 1 the goal distance
//   TEST_SENSOR_NAN           with TEST_SENSOR_ROLES: feature 1 reads NaN
//                             (a broken sensor that must not train silently)
// QPLAN_PLUGIN_ABI_VERSION may be defined on the command line (bad_abi).
#include <limits>
#include <stdexcept>

#include "qplan/errors.hpp"
#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"

#ifndef TEST_PLUGIN_NAME
#error "define TEST_PLUGIN_NAME"
#endif

namespace qplan_test {

/// Two constant features in [0, 1]; enough to be a valid sensor.
class ConstantSensor final : public qplan::Sensor {
 public:
  void configure(qplan::Params& params) override {
#ifdef TEST_SENSOR_THROWS
    if (params.getBool("config_error", false))
      throw qplan::ConfigError(params.location() + ": config_error: requested by the test");
    throw std::runtime_error("boom");
#else
    value_ = params.getDoubleIn("value", 0.0, 1.0, 0.5);
#endif
  }
  qplan::SensorSpec spec() const override {
    qplan::SensorSpec s;
    s.features.low = Eigen::VectorXd::Zero(2);
    s.features.high = Eigen::VectorXd::Ones(2);
    s.features.names = {"a", "b"};
#ifdef TEST_SENSOR_ROLES
    s.roles[qplan::feature_role::kObstacleDistance] = {0};
    s.roles[qplan::feature_role::kGoalDistance] = {1};
    s.obstacle_range = 1.0;
#endif
    return s;
  }
  void measure(const qplan::WorldQuery&, const qplan::Pose2D&, const Eigen::Vector2d&,
               Eigen::Ref<Eigen::VectorXd> out) const override {
    out.setConstant(value_);
#ifdef TEST_SENSOR_NAN
    out(1) = std::numeric_limits<double>::quiet_NaN();
#endif
  }

 private:
  double value_ = 0.5;
};

#ifdef TEST_KIND_LIE
/// Not an interface: only supplies the kind string the macro reads.
struct LiesAboutKind {
  static constexpr const char* kKind = "policy";
};
#endif
#ifdef TEST_UNKNOWN_KIND
struct UnknownKind {
  static constexpr const char* kKind = "teleporter";
};
#endif

}  // namespace qplan_test

#if defined(TEST_NULL_DESCRIPTOR)
extern "C" __attribute__((visibility("default"))) const qplan::PluginDescriptor*
qplan_plugin_descriptor() {
  return nullptr;
}
#elif defined(TEST_UNKNOWN_KIND)
QPLAN_REGISTER_PLUGIN(qplan_test::ConstantSensor, qplan_test::UnknownKind, TEST_PLUGIN_NAME,
                      "0.0.1", "test: declares a kind no interface has")
#elif defined(TEST_KIND_LIE)
QPLAN_REGISTER_PLUGIN(qplan_test::ConstantSensor, qplan_test::LiesAboutKind, TEST_PLUGIN_NAME,
                      "0.0.1", "test: declares kind policy but is a sensor")
#else
QPLAN_REGISTER_PLUGIN(qplan_test::ConstantSensor, qplan::Sensor, TEST_PLUGIN_NAME, "0.0.1",
                      "test sensor")
#endif
