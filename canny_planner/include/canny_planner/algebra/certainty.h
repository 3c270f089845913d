#pragma once
/// \file
/// \brief Three-valued answers of certified computations (DESIGN.md §4):
/// what could not be proven within a budget is Undecided, never guessed.

namespace canny {

enum class Certainty { Proven, Refuted, Undecided };

inline const char* toString(Certainty c) {
  switch (c) {
    case Certainty::Proven: return "proven";
    case Certainty::Refuted: return "refuted";
    default: return "undecided";
  }
}

}  // namespace canny
