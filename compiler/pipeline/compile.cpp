// The compiler pipeline: see compile.h.
//
// The phases recurse on the nesting of what they read and build (forms, goals,
// terms, derivations, Rex expressions). Each recursion has a limit that stops it
// with a located error: kMaxNesting (sexpr.h), kMaxTermDepth (term.h),
// kMaxGoalNesting (reduce.cpp), kMaxRexNesting and kMaxRexDepth (lower_rex.h),
// --max-depth. So that those limits, and not the C++ stack, are what a deep
// input meets, the compilation runs on a thread of its own with a large stack
// (kStackBytes of address space, reserved, not committed: only the pages a deep
// derivation touches cost memory), large enough for every limit at once even in
// an ASan build, whose frames are several times larger.
#include "pipeline/compile.h"

#include <pthread.h>

#include <exception>

#include "frontend/frontend.h"

namespace gapps {

namespace {

constexpr size_t kStackBytes = size_t{1} << 29;  // 512 MiB

std::unique_ptr<Compilation> runHere(const std::string& path, const std::string* text, const CompileOptions& opts) {
  auto c = std::make_unique<Compilation>();
  c->diags.setWarningsAsErrors(opts.strict);
  try {
    // Front end: a file that does not parse or check is not reduced.
    Module m = text ? loadModuleText(path, *text, c->sources, c->terms, c->diags)
                    : loadModule(path, c->sources, c->terms, c->diags);
    c->module = std::make_shared<const Module>(std::move(m));
    if (c->diags.hasErrors()) return c;
    // Reduction, with Rex lowering of every pair.
    c->program = reduce(c->module, c->terms, c->diags, opts.reduce);
  } catch (const FatalError&) {
  }
  return c;
}

struct Job {
  const std::string& path;
  const std::string* text;
  const CompileOptions& opts;
  std::unique_ptr<Compilation> result;
  std::exception_ptr error;  // anything else thrown (std::bad_alloc) is rethrown to the caller
};

extern "C" void* runJob(void* p) {
  auto* job = static_cast<Job*>(p);
  try {
    job->result = runHere(job->path, job->text, job->opts);
  } catch (...) {
    job->error = std::current_exception();
  }
  return nullptr;
}

std::unique_ptr<Compilation> run(const std::string& path, const std::string* text, const CompileOptions& opts) {
  Job job{path, text, opts, nullptr, nullptr};
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) == 0) {
    pthread_t thread;
    bool started = pthread_attr_setstacksize(&attr, kStackBytes) == 0 && pthread_create(&thread, &attr, runJob, &job) == 0;
    pthread_attr_destroy(&attr);
    if (started) {
      pthread_join(thread, nullptr);
      if (job.error) std::rethrow_exception(job.error);
      return std::move(job.result);
    }
  }
  return runHere(path, text, opts);  // no thread to be had (address space limited): this stack
}

}  // namespace

std::unique_ptr<Compilation> compileFile(const std::string& path, const CompileOptions& opts) {
  return run(path, nullptr, opts);
}
std::unique_ptr<Compilation> compileText(const std::string& path, const std::string& text, const CompileOptions& opts) {
  return run(path, &text, opts);
}

}  // namespace gapps
