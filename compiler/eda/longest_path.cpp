// The longest path through a yosys JSON netlist in LUT levels (see synth.h,
// longestWeightedPath): what `gapps synth` reports as an iCE40 core's LUT depth.
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "eda/synth.h"

namespace gapps::synth {

using nlohmann::json;

int longestWeightedPath(const json& netlist, const std::string& module, const std::vector<std::string>& weighted,
                        std::string* error) {
  if (!netlist.contains("modules") || !netlist["modules"].contains(module)) {
    *error = fmt::format("the netlist has no module '{}'", module);
    return 0;
  }
  const json& m = netlist["modules"][module];
  struct Cell {
    int weight = 0;
    bool ff = false;
    std::vector<long> inBits;
  };
  std::vector<Cell> cells;
  std::map<long, size_t> driver;  // signal bit -> cell driving it
  if (m.contains("cells")) {
    for (const auto& [name, c] : m["cells"].items()) {
      Cell cell;
      std::string type = c.value("type", "");
      cell.weight = std::find(weighted.begin(), weighted.end(), type) != weighted.end() ? 1 : 0;
      cell.ff = type.rfind("SB_DFF", 0) == 0 || type.rfind("$_DFF", 0) == 0 || type.rfind("$_SDFF", 0) == 0 ||
                type == "$dff" || type == "$sdff" || type == "$adff";
      const json& dirs = c.contains("port_directions") ? c["port_directions"] : json::object();
      if (!c.contains("connections")) continue;
      for (const auto& [port, bits] : c["connections"].items()) {
        std::string dir = dirs.contains(port) ? dirs[port].get<std::string>() : "input";
        for (const auto& b : bits) {
          if (!b.is_number_integer()) continue;  // constants "0", "1", "x"
          if (dir == "output")
            driver[b.get<long>()] = cells.size();
          else
            cell.inBits.push_back(b.get<long>());
        }
      }
      cells.push_back(std::move(cell));
    }
  }
  // depth[i]: weighted cells on the longest path ending at cell i, i included.
  // Iterative depth-first search (a chain of thousands of cells would overflow
  // the stack if recursive); each cell is finished once: O(cells + pins).
  std::vector<int> depth(cells.size(), 0);
  std::vector<char> state(cells.size(), 0);  // 0 new, 1 on the stack, 2 done
  int best = 0;
  for (size_t root = 0; root < cells.size(); ++root) {
    if (state[root]) continue;
    std::vector<std::pair<size_t, size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [c, next] = stack.back();
      const Cell& cell = cells[c];
      bool pushed = false;
      while (!cell.ff && next < cell.inBits.size()) {
        auto it = driver.find(cell.inBits[next++]);
        if (it == driver.end() || cells[it->second].ff) continue;
        size_t d = it->second;
        if (state[d] == 1) {
          *error = fmt::format("combinational loop in module '{}'", module);
          return 0;
        }
        if (state[d] == 0) {
          state[d] = 1;
          stack.push_back({d, 0});
          pushed = true;
          break;
        }
      }
      if (pushed) continue;
      int in = 0;
      if (!cell.ff)
        for (long b : cell.inBits) {
          auto it = driver.find(b);
          if (it != driver.end() && !cells[it->second].ff) in = std::max(in, depth[it->second]);
        }
      depth[c] = in + cell.weight;
      best = std::max(best, depth[c]);
      state[c] = 2;
      stack.pop_back();
    }
  }
  return best;
}

}  // namespace gapps::synth
