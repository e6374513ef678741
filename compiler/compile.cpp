// The compiler pipeline: see compile.h.
#include "compile.h"

namespace gapps {

static std::unique_ptr<Compilation> run(const std::string& path, const std::string* text, const CompileOptions& opts) {
  auto c = std::make_unique<Compilation>();
  c->diags.setWarningsAsErrors(opts.strict);
  try {
    // Front end: a file that does not parse or check is not reduced.
    Module m = text ? loadModuleText(path, *text, c->sources, c->sexprs, c->terms, c->diags)
                    : loadModule(path, c->sources, c->sexprs, c->terms, c->diags);
    c->module = std::make_shared<const Module>(std::move(m));
    if (c->diags.hasErrors()) return c;
    // Reduction, with Rex lowering of every pair.
    c->program = reduce(c->module, c->terms, c->diags, opts.reduce);
  } catch (const FatalError&) {
  }
  return c;
}

std::unique_ptr<Compilation> compileFile(const std::string& path, const CompileOptions& opts) {
  return run(path, nullptr, opts);
}
std::unique_ptr<Compilation> compileText(const std::string& path, const std::string& text, const CompileOptions& opts) {
  return run(path, &text, opts);
}

}  // namespace gapps
