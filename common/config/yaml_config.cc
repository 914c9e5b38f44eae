#include "common/config/yaml_config.h"

#include <cmath>

namespace drhc {

ConfigNode ConfigNode::Of(const std::string& file, YAML::Node root) {
  return ConfigNode(file, "", std::move(root), std::make_shared<std::set<std::string>>());
}

namespace {

void CollectUnread(const YAML::Node& n, const std::string& path, const std::set<std::string>& read,
                   std::vector<std::pair<std::string, std::string>>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const std::string child = path.empty() ? key : path + "." + key;
      if (kv.second.IsNull()) continue;  // null is absent (KEY=null removes a key)
      if (!read.count(child)) {
        const YAML::Node& v = kv.second;
        out->emplace_back(child, v.IsScalar() ? v.Scalar() : v.IsMap() ? "a map" : "a list");
      } else {
        CollectUnread(kv.second, child, read, out);
      }
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      CollectUnread(n[i], path + "[" + std::to_string(i) + "]", read, out);
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ConfigNode::UnreadKeys() const {
  std::vector<std::pair<std::string, std::string>> out;
  CollectUnread(node_, path_, *read_, &out);
  return out;
}

ConfigNode ConfigNode::Load(const std::string& path) {
  try {
    return Of(path, YAML::LoadFile(path));
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
}

void ConfigNode::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_ + ": key '" + Child(key) + "': " + what);
}

bool ConfigNode::Has(const std::string& key) const {
  read_->insert(Child(key));
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

bool ConfigNode::HasMap(const std::string& key) const { return Has(key) && node_[key].IsMap(); }

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (!Has(key)) Fail(key, "is missing");
  return ConfigNode(file_, Child(key), node_[key], read_);
}

std::size_t ConfigNode::size() const { return node_.IsSequence() ? node_.size() : 0; }

ConfigNode ConfigNode::operator[](std::size_t i) const {
  return ConfigNode(file_, path_ + "[" + std::to_string(i) + "]", node_[i], read_);
}

double ConfigNode::Number(const std::string& key) const {
  if (!Has(key)) Fail(key, "is missing");
  const YAML::Node n = node_[key];
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
  }
  if (!std::isfinite(v)) Fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double ConfigNode::Number(const std::string& key, double fallback) const {
  return Has(key) ? Number(key) : fallback;
}

double ConfigNode::Number(const std::string& key, double fallback, double lo, double hi) const {
  const double v = Number(key, fallback);
  if (v < lo || v > hi) {
    Fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
  }
  return v;
}

std::int64_t ConfigNode::Integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                 std::int64_t hi) const {
  const double v =
      Number(key, static_cast<double>(fallback), static_cast<double>(lo), static_cast<double>(hi));
  if (v != std::floor(v)) Fail(key, "expected an integer, got " + std::to_string(v));
  return static_cast<std::int64_t>(v);
}

std::string ConfigNode::String(const std::string& key) const {
  if (!Has(key)) Fail(key, "is missing");
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) Fail(key, "expected a string");
  return n.Scalar();
}

std::string ConfigNode::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

bool ConfigNode::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node n = node_[key];
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(key, "expected true or false, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
  }
  return v;
}

std::vector<double> ConfigNode::Numbers(const std::string& key) const {
  if (!Has(key)) Fail(key, "is missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      Fail(key + "[" + std::to_string(i) + "]",
           "expected a number, got '" + (n[i].IsScalar() ? n[i].Scalar() : std::string("a list")) +
               "'");
    }
    if (!std::isfinite(out.back())) Fail(key + "[" + std::to_string(i) + "]", "not finite");
  }
  return out;
}

}  // namespace drhc
