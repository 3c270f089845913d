// Flag parsing, JSON helpers and the subcommand registry of canny_plan.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli.h"

namespace canny::cli {

namespace {
std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> r;
  return r;
}
} // namespace

bool registerCommand(const std::string& name, Command command) {
  registry()[name] = std::move(command);
  return true;
}

const std::map<std::string, Command>& commands() { return registry(); }

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& booleanFlags) {
  auto isBoolean = [&](const std::string& f) {
    for (const auto& b : booleanFlags)
      if (b == f) return true;
    return false;
  };
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() < 3)
      throw UsageError("unexpected argument '" + a + "' (flags look like --name value)");
    std::string body = a.substr(2);
    auto eq = body.find('=');
    if (eq != std::string::npos) {
      values_[body.substr(0, eq)] = body.substr(eq + 1);
    } else if (isBoolean(body)) {
      values_[body] = "true";
    } else {
      // The next word is the value even when it starts with '-' (negative numbers).
      if (i + 1 >= argv.size()) throw UsageError("flag --" + body + " needs a value");
      values_[body] = argv[++i];
    }
  }
}

bool Args::has(const std::string& flag) const { return values_.count(flag) != 0; }

std::string Args::required(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) throw UsageError("missing required flag --" + flag);
  return it->second;
}

std::optional<std::string> Args::optional(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::vector<double> parseDoubleList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  if (text.empty()) return out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw UsageError(what + ": '" + item + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

std::vector<double> Args::doubles(const std::string& flag) const {
  return parseDoubleList(required(flag), "--" + flag);
}

std::optional<std::vector<double>> Args::optionalDoubles(const std::string& flag) const {
  if (!has(flag)) return std::nullopt;
  return doubles(flag);
}

double Args::number(const std::string& flag, double fallback) const {
  if (!has(flag)) return fallback;
  auto v = doubles(flag);
  if (v.size() != 1) throw UsageError("--" + flag + " takes one number");
  return v[0];
}

void Args::allowOnly(const std::vector<std::string>& known) const {
  for (const auto& kv : values_) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == kv.first;
    if (!ok) throw UsageError("unknown flag --" + kv.first);
  }
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string jsonArray(const std::vector<double>& v) {
  std::string o = "[";
  for (size_t i = 0; i < v.size(); ++i) o += (i ? "," : "") + jsonNumber(v[i]);
  return o + "]";
}

} // namespace canny::cli

