// jemalloc's configuration, read by the allocator when it starts (the gapps tool
// and the reduction benchmark link jemalloc: CMakeLists.txt).
//
// Why: a large compilation touches hundreds of MiB of fresh memory, and with 4 KiB
// pages the first touch of each page is a fault: at 100,000 pairs that was ~100,000
// faults and 40% of the front end and reduction. With transparent huge pages on the
// allocator's own memory (the system's THP mode is `madvise` on Debian, so the
// allocator must ask) it is ~2,000 faults, and the 100,000-pair reduction of
// bench-rules drops from ~1.1 s to ~0.5 s (bench/results/reduce.md). Unused in a
// build without jemalloc (the sanitizer builds): a global nothing reads.
extern "C" {
// NOLINTNEXTLINE: jemalloc looks this symbol up by name.
extern const char* malloc_conf;
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
