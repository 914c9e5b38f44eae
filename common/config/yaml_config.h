// Reading YAML configuration with errors that name the file, the key and the
// bad value (yaml-cpp underneath). Every getter throws ConfigError.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace drhc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A node of a loaded file together with its dotted path, for messages.
// Every key a reader asks for (Has, operator[], a getter) is recorded, so that
// after loading, UnreadKeys lists the keys nobody asked for: mistyped or
// unknown ones.
class ConfigNode {
 public:
  // Loads a file; throws ConfigError naming it when it is missing or not YAML.
  static ConfigNode Load(const std::string& path);
  // A document already in memory, read as if from file (for messages).
  static ConfigNode Of(const std::string& file, YAML::Node root);

  // The dotted paths (a.b[2].c) of every map key below this node that no
  // reader asked for, in document order, each with its value as written (a
  // scalar's text, or "a map" / "a list").
  std::vector<std::pair<std::string, std::string>> UnreadKeys() const;
  const std::string& file() const { return file_; }

  bool Has(const std::string& key) const;
  // Has(key) and its value is a map (not a scalar or a list).
  bool HasMap(const std::string& key) const;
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
  ConfigNode(std::string file, std::string path, YAML::Node node,
             std::shared_ptr<std::set<std::string>> read)
      : file_(std::move(file)), path_(std::move(path)), node_(std::move(node)), read_(std::move(read)) {}
  std::string Child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  std::string file_, path_;
  YAML::Node node_;
  std::shared_ptr<std::set<std::string>> read_;  // the paths asked for, shared by every copy
};

}  // namespace drhc
