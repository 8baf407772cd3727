#pragma once
// Estimators the user brings: a program the harness talks to over a pipe, one line per readout
// (protocol 1, docs/external_estimators.md), or a shared library with the C ABI of
// estimator/plugin_abi.h, loaded by path. Either reads exactly what a built-in reads: the log's
// readouts, one at a time, and never ground truth.

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/measurement.hpp"

namespace tunnelsim::estimator {

/// The version of the pipe protocol and of the plug-in ABI this harness speaks.
constexpr int kExternalProtocolVersion = 1;

struct ExternalEstimatorOptions {
  /// A program and its arguments, started without a shell, once per run.
  std::vector<std::string> command;
  /// Or a shared library with the C ABI of estimator/plugin_abi.h.
  std::string plugin;
  /// Options given to it, each a key and the text of its value.
  std::map<std::string, std::string> options;
  /// The folder the program runs in and relative paths are read from ("" when read: the folder
  /// of the file that named the estimator).
  std::string working_dir;
  /// How long the program may take to start or to answer one readout (s).
  double timeout_s = 10;
};

/// An external estimator that misbehaved: the message names it and the readout.
class ExternalEstimatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What an external estimator answered to the readouts so far: the distance always, the speed
/// and the variance of the distance only where it gives them (each answer the same fields).
struct ExternalAnswers {
  std::vector<Real> speed_mps;
  std::vector<Real> variance_m2;
};

/// An external estimator, as every estimator is driven: update per readout, then finish.
/// Throws ExternalEstimatorError when it cannot start, crashes, exits early, answers something
/// that is not a finite number, or stops answering within the timeout.
class ExternalEstimator : public Estimator {
 public:
  ~ExternalEstimator() override = default;
  /// Everything besides the distance it answered.
  virtual const ExternalAnswers& answers() const = 0;
};

/// A running instance of the external estimator `name` (the program started, or the library's
/// estimator created).
std::unique_ptr<ExternalEstimator> makeExternalEstimator(const std::string& name, const ExternalEstimatorOptions& options);

/// The first line the harness sends a program: protocol, version and the estimator's name.
std::string externalGreeting(const std::string& name);

}  // namespace tunnelsim::estimator
