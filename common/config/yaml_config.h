// Reading YAML configuration with errors that name the file, the key and the
// bad value (yaml-cpp underneath). Every getter throws ConfigError.
#pragma once

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace drhc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A node of a loaded file together with its dotted path, for messages.
class ConfigNode {
 public:
  // Loads a file; throws ConfigError naming it when it is missing or not YAML.
  static ConfigNode Load(const std::string& path);

  bool Has(const std::string& key) const;
  ConfigNode operator[](const std::string& key) const;  // required: throws if missing
  std::size_t size() const;
  ConfigNode operator[](std::size_t i) const;

  double Number(const std::string& key) const;
  double Number(const std::string& key, double fallback) const;
  // A number with lo ≤ v ≤ hi.
  double Number(const std::string& key, double fallback, double lo, double hi) const;
  std::int64_t Integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  std::vector<double> Numbers(const std::string& key) const;
  // true or false (YAML's spelling of them); fallback when missing.
  bool Bool(const std::string& key, bool fallback) const;

  // "FILE: key 'a.b.c'" prefix for errors about this node's children.
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  ConfigNode(std::string file, std::string path, YAML::Node node)
      : file_(std::move(file)), path_(std::move(path)), node_(std::move(node)) {}
  std::string Child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  std::string file_, path_;
  YAML::Node node_;
};

}  // namespace drhc
