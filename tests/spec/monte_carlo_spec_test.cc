// Reading and validation of the monte_carlo block.
#include "spec/monte_carlo_spec.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

MonteCarloOptions Read(const nlohmann::json& root_json) {
  ObjectReader root(root_json, "");
  MonteCarloOptions o = ReadMonteCarloBlock(root);
  root.Finish();
  return o;
}

std::string ErrorOf(const nlohmann::json& block) {
  try {
    Read({{"monte_carlo", block}});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MonteCarloSpec, DefaultsWhenAbsent) {
  const MonteCarloOptions o = Read(nlohmann::json::object());
  EXPECT_EQ(o.realizations, 20);
  EXPECT_EQ(o.duration, 100);
  EXPECT_EQ(o.time_step, 1e-3);
  EXPECT_EQ(o.transient, 10);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(o.road.frequencies, 1000);
  EXPECT_EQ(o.road.cutoff_frequency, 100);
  EXPECT_EQ(o.road.jitter, 0.05);
  EXPECT_EQ(o.actuator, Actuator::kActive);
  EXPECT_EQ(o.threads, 0);
  EXPECT_EQ(o.steps(), 100000);
  EXPECT_EQ(o.transient_steps(), 10000);
}

TEST(MonteCarloSpec, ReadsEveryKey) {
  const MonteCarloOptions o = Read({{"monte_carlo",
                                     {{"realizations", 7}, {"duration", 30}, {"time_step", 5e-4},
                                      {"transient", 2.5}, {"seed", 123456789012}, {"frequencies", 500},
                                      {"cutoff_frequency", 50}, {"jitter", 0.1},
                                      {"actuator", "semi_active_clipped"}, {"threads", 2}}}});
  EXPECT_EQ(o.realizations, 7);
  EXPECT_EQ(o.steps(), 60000);
  EXPECT_EQ(o.transient_steps(), 5000);
  EXPECT_EQ(o.seed, 123456789012u);
  EXPECT_EQ(o.road.frequencies, 500);
  EXPECT_EQ(o.actuator, Actuator::kSemiActiveClipped);
  EXPECT_EQ(o.threads, 2);
}

TEST(MonteCarloSpec, ErrorsNameThePathTheValueAndTheRule) {
  EXPECT_EQ(ErrorOf({{"realizations", 1}}),
            "/monte_carlo/realizations: 1 is not allowed (expected an integer in [2, 1000000])");
  EXPECT_EQ(ErrorOf({{"actuator", "semi"}}),
            "/monte_carlo/actuator: \"semi\" is not allowed (expected one of \"active\", "
            "\"semi_active_clipped\")");
  EXPECT_EQ(ErrorOf({{"jitter", 1.0}}),
            "/monte_carlo/jitter: 1.0 is not allowed (expected a finite number in [0, 1))");
  EXPECT_NE(ErrorOf({{"seed", -3}}).find("/monte_carlo/seed: -3"), std::string::npos);
  EXPECT_NE(ErrorOf({{"duration", "long"}}).find("/monte_carlo/duration"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"realisations", 3}}),
            "/monte_carlo/realisations: unknown key (did you mean \"realizations\"?)");
  // Couplings.
  EXPECT_NE(ErrorOf({{"transient", 100}}).find("/monte_carlo/transient: 100 is not allowed "
                                               "(expected a number < duration = 100 s"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"time_step", 0.006}}).find("/monte_carlo/time_step: 0.006"),
            std::string::npos);  // 100 s is not a whole number of 6 ms steps
  EXPECT_EQ(ErrorOf({{"time_step", 0.005}}),
            "/monte_carlo/time_step: 0.005 is not allowed (expected a step < 1 / (2 "
            "cutoff_frequency) = 0.005 s (the road cut-off must lie below the Nyquist frequency))");
  EXPECT_EQ(ErrorOf({{"time_step", 0.002}, {"cutoff_frequency", 300}}),
            "/monte_carlo/cutoff_frequency: 300 is not allowed (expected a cut-off [Hz] below "
            "the Nyquist frequency 1 / (2 time_step) = 250 Hz)");
  EXPECT_NE(ErrorOf({{"duration", 5}}).find("/monte_carlo/duration: 5 is not allowed (expected "
                                            "a number > transient = 10 s"),
            std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::array()).find("/monte_carlo: [] is not allowed"),
            std::string::npos);
}

}  // namespace
}  // namespace halfcar
