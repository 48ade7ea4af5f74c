// Shared by the libFuzzer harnesses: report a broken contract as a crash (libFuzzer then saves the
// input as crash-<sha1> and the run fails).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace cmglab::fuzz {

[[noreturn]] inline void Broken(const std::string& what, const std::string& input) {
  std::fprintf(stderr, "cmglab fuzz: contract broken: %s\n-- input --\n%s\n-- end --\n",
               what.c_str(), input.c_str());
  std::abort();
}

// One line of text (ends with its only '\n', or has none).
inline bool OneLine(const std::string& s) {
  const auto nl = s.find('\n');
  return nl == std::string::npos || nl + 1 == s.size();
}

// The contract of a reader that rejects bad input with exceptions of type E (named `type` in the
// report): run() returns, or throws an E whose message is one line starting with `name` (what the
// input is called). Returns "" if it holds, else what broke it; *accepted (may be null) says
// whether run() returned.
template <class E, class Run>
std::string OneLineErrorNaming(const Run& run, const std::string& name, const std::string& type,
                               bool* accepted) {
  if (accepted) *accepted = false;
  try {
    run();
    if (accepted) *accepted = true;
  } catch (const E& e) {
    const std::string m = e.what();
    if (m.rfind(name, 0) != 0) return "error does not start with '" + name + "': " + m;
    if (!OneLine(m)) return "error is not one line: " + m;
  } catch (const std::exception& e) {
    return "not " + type + ": " + e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
  return "";
}

}  // namespace cmglab::fuzz
