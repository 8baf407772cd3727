// The user's own estimators: a program over the pipe protocol and a plug-in with the C ABI. The
// worked examples must give the built-in standard's numbers; every way a program can misbehave
// fails its run with a message naming it and the readout, and never hangs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "estimator/estimators.hpp"
#include "estimator/external.hpp"

namespace tunnelsim::estimator {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSource = TUNNELSIM_SOURCE_DIR;

SensorLog fieldLog() { return readLogFile(kSource + "/tests/estimator/data/ceiling_leds_50m.csv"); }

ExternalEstimatorOptions python(const std::string& script) {
  ExternalEstimatorOptions o;
  o.command = {"/usr/bin/python3", script};
  return o;
}

/// A Python program written to a scratch folder, for the misbehaving cases.
ExternalEstimatorOptions script(const std::string& name, const std::string& body, double timeout_s = 10) {
  const fs::path dir = fs::temp_directory_path() / "tunnelsim_external_test";
  fs::create_directories(dir);
  const fs::path path = dir / (name + ".py");
  // rows(): the readouts' rows, after the header.
  std::ofstream(path) << "import sys\n"
                         "def rows():\n"
                         "    for line in sys.stdin:\n"
                         "        if line.startswith('columns '): break\n"
                         "    yield from sys.stdin\n"
                      << body;
  ExternalEstimatorOptions o = python(path.string());
  o.timeout_s = timeout_s;
  return o;
}

/// The program's error on the log (fails the test when there is none).
std::string errorOf(const std::string& name, const ExternalEstimatorOptions& o, const SensorLog& log) {
  try {
    const auto e = makeExternalEstimator(name, o);
    runEstimator(*e, log);
  } catch (const ExternalEstimatorError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

std::vector<double> builtInStandard(const SensorLog& log, MeasurementOptions m = {}) {
  StandardEstimator standard(m);
  return runEstimator(standard, log).distance_m;
}

TEST(ExternalEstimator, ThePythonExampleIsThePapersStandardBitForBit) {
  const SensorLog log = fieldLog();
  const auto e = makeExternalEstimator("mine", python(kSource + "/examples/python/standard.py"));
  const DistanceTrack track = runEstimator(*e, log);
  ASSERT_EQ(track.distance_m.size(), log.size());
  EXPECT_EQ(track.distance_m, builtInStandard(log));
  EXPECT_GT(track.distance_m.back(), 10.0);
  EXPECT_TRUE(track.speed_mps.empty());
}

TEST(ExternalEstimator, ItsOptionsReachIt) {
  const SensorLog log = fieldLog();
  ExternalEstimatorOptions o = python(kSource + "/examples/python/standard.py");
  o.options = {{"range_scale", "1.2"}, {"axis", "x"}, {"gyro_compensation", "true"}};
  MeasurementOptions m;
  m.range_scale = 1.2, m.axis = FlowAxis::X, m.gyro_compensation = true;
  EXPECT_EQ(runEstimator(*makeExternalEstimator("mine", o), log).distance_m, builtInStandard(log, m));
}

TEST(ExternalEstimator, TheCppProgramAndThePluginAreThePapersStandard) {
  const SensorLog log = fieldLog();
  ExternalEstimatorOptions pipe;
  pipe.command = {TUNNELSIM_STANDARD_PIPE};
  ExternalEstimatorOptions plugin;
  plugin.plugin = TUNNELSIM_STANDARD_PLUGIN;
  plugin.options = {{"range_offset_cm", "-90"}};
  pipe.options = plugin.options;
  MeasurementOptions m;
  m.range_offset_cm = -90;
  EXPECT_EQ(runEstimator(*makeExternalEstimator("pipe", pipe), log).distance_m, builtInStandard(log, m));
  EXPECT_EQ(runEstimator(*makeExternalEstimator("plugin", plugin), log).distance_m, builtInStandard(log, m));
}

TEST(ExternalEstimator, RunsInTheSetOfEstimatorsTabledAfterTheBuiltIns) {
  const SensorLog log = fieldLog();
  EstimatorsOptions options;
  options.external["mine"] = python(kSource + "/examples/python/standard.py");
  const auto tracks = runEstimators(options, log);
  ASSERT_TRUE(tracks.count("mine"));
  EXPECT_EQ(tracks.at("mine").distance_m, tracks.at("standard").distance_m);
  EXPECT_EQ(makeEstimators(options).back().name, "mine");
}

TEST(ExternalEstimator, ASpeedAndAVarianceAreKeptBesideTheDistance) {
  SensorLog log = fieldLog();
  log.resize(5);
  const auto o = script("three", "for k, line in enumerate(rows()):\n"
                                 "    print(k, 0.5 * k, 0.25, flush=True)\n");
  const DistanceTrack t = runEstimator(*makeExternalEstimator("three", o), log);
  EXPECT_EQ(t.distance_m, (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(t.speed_mps, (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  EXPECT_EQ(t.variance_m2, (std::vector<double>(5, 0.25)));
}

TEST(ExternalEstimator, ItSeesTheGreetingItsOptionsAndTheLogsColumns) {
  SensorLog log(1);
  log[0].t_us = 100000, log[0].range_raw_cm = 250;
  // Answers with the number of header lines that came as the protocol says.
  auto o = script("header", "lines = [sys.stdin.readline() for _ in range(4)]\n"
                            "ok = [lines[0] == 'tunnelsim-estimator 1 hdr\\n', lines[1] == 'option a 1\\n',\n"
                            "      lines[2] == 'option b two words\\n', lines[3].startswith('columns t_us,frame_count')]\n"
                            "row = sys.stdin.readline().split(',')\n"
                            "print(sum(ok) + (row[0] == '100000') + (row[12] == '250'), flush=True)\n");
  o.options = {{"a", "1"}, {"b", "two words"}};
  EXPECT_EQ(runEstimator(*makeExternalEstimator("hdr", o), log).distance_m, std::vector<double>{6});
}

// Each misbehaviour fails with its name and the readout, in well under its timeout.

TEST(ExternalEstimator, AProgramThatCrashesFailsNamingTheReadout) {
  const auto o = script("crash", "import os, signal\n"
                                 "for k, line in enumerate(rows()):\n"
                                 "    if k == 7: os.kill(os.getpid(), signal.SIGSEGV)\n"
                                 "    print(k, flush=True)\n");
  const std::string e = errorOf("crashes", o, fieldLog());
  EXPECT_THAT(e, HasSubstr("estimator 'crashes', readout 8 "));
  EXPECT_THAT(e, HasSubstr("killed by signal 11"));
}

TEST(ExternalEstimator, AProgramThatExitsEarlyFailsAndItsStderrIsQuoted) {
  const auto o = script("early", "for k, line in enumerate(rows()):\n"
                                 "    if k == 3:\n"
                                 "        print('giving up here', file=sys.stderr)\n"
                                 "        sys.exit(3)\n"
                                 "    print(k, flush=True)\n");
  const std::string e = errorOf("early", o, fieldLog());
  EXPECT_THAT(e, HasSubstr("readout 4 "));
  EXPECT_THAT(e, HasSubstr("exited with status 3"));
  EXPECT_THAT(e, HasSubstr("giving up here"));
}

TEST(ExternalEstimator, GarbageAndNanAreRefused) {
  for (const std::string& answer : {"'twelve'", "'nan'", "'1.5 inf'", "'1 2 3 4'", "''", "'3m'"}) {
    const auto o = script("garbage", "for k, line in enumerate(rows()):\n"
                                     "    print(k if k < 3 else " + answer + ", flush=True)\n");
    const std::string e = errorOf("bad", o, fieldLog());
    EXPECT_THAT(e, HasSubstr("estimator 'bad', readout 4 ")) << answer;
    EXPECT_THAT(e, HasSubstr("expected 'distance_m [speed_mps [variance_m2]]'")) << answer;
  }
}

TEST(ExternalEstimator, AnswersThatChangeTheirFieldsAreRefused) {
  const auto o = script("fields", "for k, line in enumerate(rows()):\n"
                                  "    print(k, 1 if k < 3 else '', flush=True)\n");
  EXPECT_THAT(errorOf("fields", o, fieldLog()), HasSubstr("readout 4 "));
}

TEST(ExternalEstimator, AProgramThatStopsAnsweringIsStoppedAfterItsTimeout) {
  const auto o = script("hang", "import time\n"
                                "for k, line in enumerate(rows()):\n"
                                "    if k == 4: time.sleep(60)\n"
                                "    print(k, flush=True)\n",
                        0.5);
  const auto start = std::chrono::steady_clock::now();
  const std::string e = errorOf("hangs", o, fieldLog());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_THAT(e, HasSubstr("readout 5 "));
  EXPECT_THAT(e, HasSubstr("no answer within 0.5 s"));
  EXPECT_LT(seconds, 30.0);  // stopped, not waited out
}

TEST(ExternalEstimator, AProgramThatCannotStartOrFailsAtTheEndSaysSo) {
  ExternalEstimatorOptions missing;
  missing.command = {"/nonexistent/estimator"};
  EXPECT_THAT(errorOf("missing", missing, fieldLog()), HasSubstr("cannot start '/nonexistent/estimator'"));
  const auto end = script("end", "for k, line in enumerate(rows()):\n"
                                 "    print(k, flush=True)\n"
                                 "sys.exit(4)\n");
  EXPECT_THAT(errorOf("end", end, fieldLog()), HasSubstr("exited with status 4 after its last readout"));
}

TEST(ExternalEstimator, APluginThatIsNoneOrCannotLoadSaysSo) {
  ExternalEstimatorOptions o;
  o.plugin = "/nonexistent/plugin.so";
  EXPECT_THAT(errorOf("p", o, fieldLog()), HasSubstr("cannot load plug-in"));
  o.plugin = "/usr/lib/x86_64-linux-gnu/libm.so.6";
  EXPECT_THAT(errorOf("p", o, fieldLog()), HasSubstr("exports no tunnelsim_estimator_abi_version"));
  o.plugin = TUNNELSIM_STANDARD_PLUGIN;
  o.options = {{"no_such_option", "1"}};
  EXPECT_THAT(errorOf("p", o, fieldLog()), HasSubstr("create failed: unknown option 'no_such_option'"));
}

}  // namespace
}  // namespace tunnelsim::estimator
