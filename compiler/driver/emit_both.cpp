// Emission into per-selector directories: see emit_both.h.
#include "driver/emit_both.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "support/output.h"
#include "driver/commands.h"

namespace gapps::driver {

std::string portsFromManifest(const std::string& manifest, std::vector<HdlPort>& out) {
  nlohmann::json j = nlohmann::json::parse(manifest, nullptr, false);
  if (j.is_discarded() || !j.contains("ports") || !j["ports"].is_array()) return "the manifest has no port list";
  out.clear();
  for (const auto& p : j["ports"]) {
    if (!p.contains("name") || !p.contains("direction") || !p.contains("width"))
      return "a manifest port lacks its name, direction or width";
    out.push_back({p["name"].get<std::string>(), p["width"].get<int>(), p["direction"].get<std::string>() == "input",
                   p.value("signed", false), p.value("source_name", std::string())});
  }
  return "";
}

bool emitInto(const CompiledProgram& c, SelectorKind k, const std::string& dir, EmittedDesign& out) {
  EmitResult r = lowerCircuit(c, k, kVersion);
  if (!r.ok()) {
    std::cerr << renderFailure(c.sources(), std::move(r.errors));
    return false;
  }
  std::error_code ec;
  std::string abs = std::filesystem::absolute(dir, ec).lexically_normal().string();
  if (ec) abs = dir;
  if (!abs.empty() && abs.back() == '/') abs.pop_back();
  out.selector = selectorName(k);
  out.dir = abs;
  out.module = r.moduleName;
  out.verilog = abs + "/" + r.moduleName + ".v";
  out.ports = r.ports;
  std::string err = writeFilesAtomically({{out.verilog, r.verilog}, {abs + "/" + r.moduleName + ".json", r.manifest}});
  if (!err.empty()) {
    std::cerr << "gapps: " << err << "\n";
    return false;
  }
  return true;
}

}  // namespace gapps::driver
