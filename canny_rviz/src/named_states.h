#pragma once
/// \file
/// \brief Named joint states of the planner panel ("home", "stretched", ...):
/// kept in the rviz configuration as one line of text and optionally seeded
/// from the ROS parameter `/canny_rviz/named_states` ({name: [values]}).

#include <map>
#include <string>
#include <vector>

namespace canny_rviz {

class NamedStates {
public:
  /// Values in the planning group's joint order (radians, metres).
  void set(const std::string& name, const std::vector<double>& values);
  bool remove(const std::string& name);
  const std::vector<double>* find(const std::string& name) const;
  std::vector<std::string> names() const;
  bool empty() const { return states_.empty(); }

  /// "name=v1,v2;name2=v1,v2"; names may not contain '=' or ';'.
  std::string serialize() const;
  /// Parses serialize()'s form; entries that do not parse are skipped and
  /// named in `skipped` (so a hand-edited config never takes the panel down).
  static NamedStates parse(const std::string& text, std::vector<std::string>* skipped = nullptr);

  /// "v1,v2,v3" with round-trip precision.
  static std::string formatValues(const std::vector<double>& values);
  /// Parses formatValues()'s form; false (and `values` untouched) when an
  /// entry is not a finite number or the list is empty.
  static bool parseValues(const std::string& text, std::vector<double>& values);

private:
  std::map<std::string, std::vector<double>> states_;
};

} // namespace canny_rviz
