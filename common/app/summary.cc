#include "common/app/summary.h"

#include <fstream>

namespace drhc {

std::string SiblingLog(std::string path, const std::string& suffix) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  path.insert(has_ext ? dot : path.size(), suffix);
  return path;
}

std::filesystem::path SummaryPath(const std::string& log, const std::string& name) {
  return std::filesystem::path(log).parent_path() / (name + ".summary.json");
}

nlohmann::json DatagramsJson(const wire::DecodeStats& d) {
  nlohmann::json rejected = nlohmann::json::object();
  for (int i = 0; i < wire::kRejectReasons; ++i) {
    if (d.rejected[i]) rejected[std::string(ToString(static_cast<wire::Reject>(i)))] = d.rejected[i];
  }
  return {{"accepted", d.accepted}, {"rejected", d.total_rejected()}, {"rejected_by", rejected}};
}

void WriteSummary(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream f(path);
  f << j.dump(2) << '\n';
  if (!f.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace drhc
