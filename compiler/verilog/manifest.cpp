// The JSON manifest of an emitted circuit (verilog.h): ports with their source
// names, widths and encodings, the string tables, and every pair's wires and
// source locations; keys in a fixed order, so the text is deterministic.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "verilog/module_writer.h"
#include "verilog/text.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"

namespace gapps::vlog {

namespace {

using ojson = nlohmann::ordered_json;

// Field defaults fit 64 bits, signed or unsigned.
ojson asJsonInt(i128 v) {
  return v < 0 ? ojson(static_cast<int64_t>(v)) : ojson(static_cast<uint64_t>(v));
}

class ManifestWriter {
public:
  ManifestWriter(const Program& p, const SourceManager& sm, const EmitOptions& o, const VerilogNames& names)
      : p_(p), sm_(sm), opts_(o), names_(names) {}
  ojson manifest() const;

private:
  const std::vector<FieldDecl>& fields() const { return p_.fields(); }
  bool isStrField(size_t f) const { return fields()[f].type.kind == VType::Str; }
  std::string condWire(size_t k) const { return names_.condWire(k); }
  std::string actionWire(size_t k, size_t f) const { return names_.actionWire(k, f); }

  const Program& p_;
  const SourceManager& sm_;
  const EmitOptions& opts_;
  const VerilogNames& names_;
};

ojson ManifestWriter::manifest() const {
  ojson m;
  m["format"] = "gapps-manifest";
  m["format_version"] = 1;
  m["tool"] = {{"name", "gapps"}, {"version", opts_.toolVersion}};
  m["source"] = p_.module->mainFile;
  m["module"] = names_.module;
  m["core_module"] = names_.core;
  m["verilog"] = names_.module + ".v";
  m["selector"] = selectorName(opts_.selector);
  m["optimized"] = opts_.optimized;
  m["options"] = emitOptionsText(opts_);  // every option of `gapps emit` that changes the output
  m["latency"] = 1;
  m["clock"] = "clk";
  m["reset"] = {{"port", "rst"}, {"synchronous", true}, {"active", "high"}};
  ojson ports = ojson::array();
  auto port = [](const std::string& name, const char* dir, int width, bool sgn, const char* kind) {
    ojson j;
    j["name"] = name;
    j["direction"] = dir;
    j["width"] = width;
    j["signed"] = sgn;
    j["kind"] = kind;
    return j;
  };
  ports.push_back(port("clk", "input", 1, false, "clock"));
  ports.push_back(port("rst", "input", 1, false, "reset"));
  for (size_t i = 0; i < p_.inputs().size(); ++i) {
    const InputDecl& in = p_.inputs()[i];
    ValueType t = in.type.valueType();
    ojson j = port(names_.inputs[i], "input", t.width, t.isSigned, "input");
    j["source_name"] = in.name;
    j["type"] = in.type.str();
    j["index"] = i;
    ports.push_back(j);
  }
  for (size_t f = 0; f < fields().size(); ++f) {
    const FieldDecl& fd = fields()[f];
    ojson j = port(names_.fields[f], "output", fieldPortWidth(p_, f), fd.type.kind == VType::Int && fd.type.isSigned,
                   "field");
    j["source_name"] = fd.name;
    j["type"] = fd.type.str();
    j["index"] = f;
    j["encoding"] = fd.type.kind == VType::Str ? "string-index" : fd.type.kind == VType::Bool ? "bool" : "integer";
    j["default"] = fd.type.kind == VType::Str ? ojson(0) : asJsonInt(fd.dflt);
    if (fd.type.kind == VType::Str) j["default_string"] = fd.dfltString;
    ports.push_back(j);
  }
  ports.push_back(port("error", "output", 1, false, "error"));
  m["ports"] = ports;
  ojson tables = ojson::array();
  for (size_t f = 0; f < fields().size(); ++f)
    if (isStrField(f)) tables.push_back({{"field", fields()[f].name}, {"port", names_.fields[f]},
                                         {"strings", p_.stringTables[f]}});
  m["string_tables"] = tables;
  ojson pairs = ojson::array();
  const std::vector<std::vector<char>> carried = carriedFields(p_);
  for (size_t k = 0; k < p_.pairs.size(); ++k) {
    const Pair& pr = p_.pairs[k];
    ojson j;
    j["index"] = k;
    j["goal"] = pr.origin.goal;
    j["location"] = sm_.format(pr.origin.formLoc);
    j["rule_location"] = pr.origin.ruleLoc.valid() ? ojson(sm_.format(pr.origin.ruleLoc)) : ojson(nullptr);
    j["cond_wire"] = condWire(k);
    ojson acts = ojson::array();
    // null: no wire (a ⊥ field that the pair's part of a product does not carry)
    for (size_t f = 0; f < fields().size(); ++f) acts.push_back(carried[k][f] ? ojson(actionWire(k, f)) : ojson(nullptr));
    j["action_wires"] = acts;
    pairs.push_back(j);
  }
  m["pairs"] = pairs;
  if (p_.factored()) {
    // The tree (ir/program.h): a block is a list of items, "pair k" or
    // "product q"; a product's parts are blocks.
    auto block = [&](const Block& b) {
      ojson items = ojson::array();
      for (const Item& it : b.items) items.push_back(fmt::format("{} {}", it.kind == Item::PairItem ? "pair" : "product", it.index));
      return items;
    };
    ojson prods = ojson::array();
    for (size_t q = 0; q < p_.products.size(); ++q) {
      const Product& pd = p_.products[q];
      ojson j;
      j["index"] = q;
      j["goal"] = pd.origin.goal;
      j["location"] = sm_.format(pd.origin.formLoc);
      j["valid_wire"] = fmt::format("{}x{}_valid", names_.sel, q);
      j["flat_pairs"] = flatCount(p_, Item{Item::ProductItem, static_cast<uint32_t>(q)});
      ojson parts = ojson::array();
      for (const Block& b : pd.parts) parts.push_back(block(b));
      j["parts"] = parts;
      // Merger units: the field, and the wire of the product's merged value.
      ojson merges = ojson::array();
      for (const Merge& mg : pd.merges) {
        ojson u;
        u["field"] = p_.fields()[mg.field].name;
        u["wire"] = fmt::format("{}x{}_{}", names_.sel, q, names_.fields[mg.field]);
        merges.push_back(u);
      }
      j["merges"] = merges;
      prods.push_back(j);
    }
    m["products"] = prods;
    m["top"] = block(p_.top);
  }
  return m;
}

}  // namespace

std::string manifestJson(const Program& p, const SourceManager& sm, const EmitOptions& o, const VerilogNames& names) {
  return ManifestWriter(p, sm, o, names).manifest().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
         "\n";
}

}  // namespace gapps::vlog
