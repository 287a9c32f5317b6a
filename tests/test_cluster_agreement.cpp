// How cluster ranks stop together (apps/cluster_agreement.hpp) and name the setting they disagree on
// (apps/cluster_settings.hpp), on in-process ranks: the same logic mpirun runs, without processes.
#include <gtest/gtest.h>

#include <functional>
#include <thread>

#include "cluster_agreement.hpp"
#include "cluster_settings.hpp"
#include "commands.hpp"
#include <strata/composite/in_process_communicator.hpp>

namespace strata::app {
namespace {

struct Outcome {
  bool threw = false;
  int exit_code = 0;
  std::string line;
  int steps_run = 0;  // work bodies this rank ran
};

// Runs `body` on `ranks` in-process ranks, each with its own RankAgreement.
std::vector<Outcome> on_ranks(int ranks, const std::function<void(RankAgreement&, Outcome&)>& body) {
  InProcessHub hub(ranks);
  std::vector<Outcome> outcomes(std::size_t(ranks), Outcome{});
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        RankAgreement agreement(hub.rank(r));
        Outcome& mine = outcomes[std::size_t(r)];
        try {
          body(agreement, mine);
        } catch (const AgreedFailure& e) {
          mine.threw = true;
          mine.exit_code = e.exit_code();
          mine.line = e.line();
        }
      });
  }
  return outcomes;
}

TEST(ClusterAgreement, AFailureOnOneRankStopsEveryRankWithItsMessageOnRankZeroOnly) {
  auto outcomes = on_ranks(4, [](RankAgreement& agreement, Outcome& mine) {
    agreement.step([&] {
      ++mine.steps_run;
      if (agreement.communicator().rank() == 2) throw InputError("vol.raw: cannot open volume file");
    });
    agreement.step([&] { ++mine.steps_run; });  // never reached
  });
  for (std::size_t r = 0; r < outcomes.size(); ++r) {
    EXPECT_TRUE(outcomes[r].threw) << r;
    EXPECT_EQ(outcomes[r].exit_code, kExitBadInput) << r;
    EXPECT_EQ(outcomes[r].steps_run, 1) << r;
    EXPECT_EQ(outcomes[r].line, r == 0 ? "rank 2: vol.raw: cannot open volume file" : "") << r;
  }
}

TEST(ClusterAgreement, TheFirstFailingRankIsReportedWithItsOwnExitCode) {
  auto outcomes = on_ranks(3, [](RankAgreement& agreement, Outcome&) {
    agreement.step([&] {
      if (agreement.communicator().rank() == 1) throw std::runtime_error("Vulkan went away");
      if (agreement.communicator().rank() == 2) throw InputError("bad input");
    });
  });
  for (const Outcome& o : outcomes) EXPECT_EQ(o.exit_code, kExitFailure);
  EXPECT_EQ(outcomes[0].line, "rank 1: Vulkan went away");
}

TEST(ClusterAgreement, AFailureOnEveryRankReadsAsInOneProcess) {
  auto outcomes = on_ranks(3, [](RankAgreement& agreement, Outcome&) {
    agreement.step([] { throw InputError("scene.json: bogus: unknown key"); });
  });
  for (const Outcome& o : outcomes) EXPECT_EQ(o.exit_code, kExitBadInput);
  EXPECT_EQ(outcomes[0].line, "scene.json: bogus: unknown key");
}

TEST(ClusterAgreement, StepsThatSucceedEverywhereReturnTheirResults) {
  auto outcomes = on_ranks(3, [](RankAgreement& agreement, Outcome& mine) {
    mine.steps_run = agreement.step([&] { return agreement.communicator().rank() + 10; });
  });
  for (std::size_t r = 0; r < outcomes.size(); ++r) {
    EXPECT_FALSE(outcomes[r].threw);
    EXPECT_EQ(outcomes[r].steps_run, int(r) + 10);
  }
}

TEST(ClusterAgreement, ADeferredFailureSkipsTheNextStepsWorkAndFailsIt) {
  auto outcomes = on_ranks(2, [](RankAgreement& agreement, Outcome& mine) {
    if (agreement.communicator().rank() == 0) agreement.defer([] { throw InputError("frames/1.exr: cannot write"); });
    agreement.step([&] { ++mine.steps_run; });
  });
  EXPECT_EQ(outcomes[0].steps_run, 0);
  EXPECT_EQ(outcomes[1].steps_run, 1);
  for (const Outcome& o : outcomes) EXPECT_EQ(o.exit_code, kExitBadInput);
  EXPECT_EQ(outcomes[0].line, "rank 0: frames/1.exr: cannot write");
}

TEST(ClusterAgreement, AStepInsideAStepFailsInsteadOfCallingACollective) {
  auto outcomes = on_ranks(2, [](RankAgreement& agreement, Outcome&) {
    agreement.step([&] { agreement.step([] {}); });
  });
  for (const Outcome& o : outcomes) EXPECT_EQ(o.exit_code, kExitFailure);
  EXPECT_NE(outcomes[0].line.find("inside a step"), std::string::npos) << outcomes[0].line;
}

Settings settings_with_step(double step) {
  Scene scene;
  scene.render.step = step;
  return scene_settings(scene);
}

TEST(ClusterSettings, ARankWithAnotherStepIsRefusedNamingTheSettingAndBothValues) {
  auto outcomes = on_ranks(3, [](RankAgreement& agreement, Outcome&) {
    agree_on_settings(agreement, settings_with_step(agreement.communicator().rank() == 2 ? 0.02 : 0.01));
  });
  for (const Outcome& o : outcomes) EXPECT_EQ(o.exit_code, kExitBadInput);
  EXPECT_EQ(outcomes[0].line.rfind("rank 2: render.step is 0.02 here but 0.01 on rank 0", 0), 0u) << outcomes[0].line;
}

TEST(ClusterSettings, ValuesThatDifferBeyondShortFormAreShownInFull) {
  const auto difference = settings_with_step(0.1).difference_from(settings_with_step(0.1 + 1e-12));
  ASSERT_TRUE(difference);
  EXPECT_NE(difference->find("0.10000000000000001 here but 0.10000000000100001"), std::string::npos) << *difference;
}

TEST(ClusterSettings, SameSettingsAgreeAfterTheTripThroughAMessage) {
  Scene scene;
  scene.camera.eye = {1, 2, 3};
  const Settings settings = scene_settings(scene);
  EXPECT_FALSE(Settings::decode(settings.encode()).difference_from(settings));
  Scene moved = scene;
  moved.camera.eye.z = 4;
  const auto difference = scene_settings(moved).difference_from(settings);
  ASSERT_TRUE(difference);
  EXPECT_NE(difference->find("camera.eye is [1, 2, 4] here but [1, 2, 3]"), std::string::npos) << *difference;
}

TEST(ClusterSettings, ASettingsListOfAnotherLengthIsADifference) {
  Settings shorter = settings_with_step(0.5), longer = settings_with_step(0.5);
  longer.add("one more", 1);
  EXPECT_TRUE(shorter.difference_from(longer));
  EXPECT_TRUE(longer.difference_from(shorter));
}

TEST(ClusterSettings, AMalformedMessageIsAnError) {
  std::vector<std::byte> message = settings_with_step(0.5).encode();
  message.resize(message.size() - 3);
  EXPECT_THROW(Settings::decode(message), std::runtime_error);
}

}  // namespace
}  // namespace strata::app
