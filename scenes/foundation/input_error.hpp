// The one error type for bad input: a file's content (scene, network, GA checkpoint, report,
// training curve), the command line, or a file that cannot be read or written. The CLI prints
// every one as "multinav: error: <what>" with exit status 2, so one catch serves them all.
#pragma once

#include <stdexcept>
#include <string>

namespace multinav {

/// An std::invalid_argument, so that code catching that (the Python bindings, which map it to
/// ValueError) needs no list of the input error types.
class InputError : public std::invalid_argument {
 public:
  /// The message is "<source>: <field>: <problem>", without the field when it is empty.
  InputError(std::string source, std::string field, std::string problem);
  /// A message already naming what it is about (a file system error, a command-line option),
  /// kept whole as the problem.
  explicit InputError(const std::string& message);

  /// The file (or other origin, e.g. a built-in scene's name); empty for a whole message.
  const std::string& source() const { return source_; }
  /// Where in the source: a JSON path ("options.seed"), a robot, a CSV line; may be empty.
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::string field_;
  std::string problem_;
};

}  // namespace multinav
