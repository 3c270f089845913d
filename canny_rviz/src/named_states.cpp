#include "named_states.h"

#include <cmath>
#include <sstream>

namespace canny_rviz {

void NamedStates::set(const std::string& name, const std::vector<double>& values) { states_[name] = values; }

bool NamedStates::remove(const std::string& name) { return states_.erase(name) != 0; }

const std::vector<double>* NamedStates::find(const std::string& name) const {
  auto it = states_.find(name);
  return it == states_.end() ? nullptr : &it->second;
}

std::vector<std::string> NamedStates::names() const {
  std::vector<std::string> out;
  for (const auto& kv : states_) out.push_back(kv.first);
  return out;
}

std::string NamedStates::formatValues(const std::vector<double>& values) {
  std::ostringstream o;
  o.precision(17);
  for (size_t i = 0; i < values.size(); ++i) o << (i ? "," : "") << values[i];
  return o.str();
}

bool NamedStates::parseValues(const std::string& text, std::vector<double>& values) {
  std::vector<double> parsed;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != item.size() || !std::isfinite(v)) return false;
    parsed.push_back(v);
  }
  if (parsed.empty()) return false;
  values = parsed;
  return true;
}

std::string NamedStates::serialize() const {
  std::string out;
  for (const auto& kv : states_) {
    if (!out.empty()) out += ';';
    out += kv.first + '=' + formatValues(kv.second);
  }
  return out;
}

NamedStates NamedStates::parse(const std::string& text, std::vector<std::string>* skipped) {
  NamedStates out;
  std::stringstream entries(text);
  std::string entry;
  while (std::getline(entries, entry, ';')) {
    if (entry.empty()) continue;
    auto eq = entry.find('=');
    std::vector<double> values;
    if (eq == std::string::npos || eq == 0 || !parseValues(entry.substr(eq + 1), values)) {
      if (skipped) skipped->push_back(entry);
      continue;
    }
    out.set(entry.substr(0, eq), values);
  }
  return out;
}

} // namespace canny_rviz
