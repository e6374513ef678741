// The serial-interface harness: a software host that drives a Verilated
// <module>_uart bit by bit on rx, decodes its tx line, and checks every result
// against the reference evaluator.
//
// Command line (run by `gapps cosim FILE --interface uart`):
//
//   MODEL FILE [--max-depth D --max-pairs P --strict] [--vectors N] [--seed S]
//         [--show K] --baud B --clock-hz F --uart-timeout T
//
// First the header registers are read (magic, version, the layout signature,
// which must be the one the program's register map has here: a model built
// from another layout is refused). Then for each input vector (corners first,
// then random, as `gapps cosim`): one 'U' frame writes every input register
// and commits (several 'W' frames and a 'C' when the inputs exceed 255 bytes),
// and must be answered ACK; one 'R' frame reads every output register and the
// `error` pin is read too; each must equal the evaluator's result for the
// vector. Every 16th vector also reads the input registers back (the committed
// values, extended) and the commit counter. Before every 7th vector one
// malformed frame goes out, in turn:
//   - an unknown command byte: must be answered NAK, then the line idles for
//     the timeout;
//   - a 'U' frame whose first data byte has a bad stop bit, followed by the rest
//     of the frame: no reply;
//   - a short 'U' frame (the data stops half-way), then the line idles: no reply;
//   - a break (the line low for two byte times): no reply;
// and the outputs are then read: they must still be the previous vector's
// (nothing was committed), and the commit counter unchanged. The interface
// must then take the next vector normally: no malformed frame may wedge it.
// A reply that does not come within its time, or a byte the circuit sends
// with a bad stop bit, is a mismatch too. Bits are held for the exact number
// of clocks per bit the circuit uses, so the test is of the logic, not of
// rate tolerance. Cost: about 10 x clocks-per-bit clock ticks per byte.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <deque>
#include <iostream>

#include "support/cli_parse.h"
#include "sim/harness_program.h"
#include "ir/eval.h"
#include "sim/uart_model.h"
#include "sim/vectors.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"
#include "verilog/uart.h"

namespace gapps::sim {

namespace {

struct Options {
  HarnessProgram program;  // FILE and its compile options
  uint64_t vectors = 1000;
  uint64_t seed = 1;
  int show = 5;
  long baud = 115200, clockHz = 12000000;
  int timeoutBits = 256;
};

// The host's end of the line: sends bytes bit by bit on rx and decodes tx.
class Line {
public:
  Line(UartModel& m, long cpb) : m_(m), cpb_(cpb) { m_.setRx(true); }

  void tick() {
    m_.tick();
    ++ticks_;
    bool t = m_.tx();
    // The decoder samples each bit in its middle, timed from the start bit's falling edge.
    if (!inFrame_) {
      if (prevTx_ && !t) {
        inFrame_ = true;
        count_ = 0;
        bit_ = -1;
      }
    } else {
      ++count_;
      long at = cpb_ / 2 + (bit_ + 1) * cpb_;
      if (count_ == at) {
        if (bit_ == -1) {
          if (t) inFrame_ = false;  // a glitch
        } else if (bit_ < 8) {
          shift_ = static_cast<uint8_t>((shift_ >> 1) | (t ? 0x80 : 0));
        } else {
          if (!t) ++badStops_;
          else received_.push_back(shift_);
          inFrame_ = false;
        }
        ++bit_;
      }
    }
    prevTx_ = t;
  }

  void hold(bool level, long clocks) {
    m_.setRx(level);
    for (long i = 0; i < clocks; ++i) tick();
  }

  void sendByte(uint8_t b, bool badStop = false) {
    hold(false, cpb_);
    for (int i = 0; i < 8; ++i) hold((b >> i) & 1, cpb_);
    hold(!badStop, cpb_);
    if (badStop) hold(true, cpb_);  // back to idle after the bad stop bit
  }

  void send(const std::vector<uint8_t>& bytes) {
    for (uint8_t b : bytes) sendByte(b);
  }

  void idleBits(long bits) { hold(true, bits * cpb_); }

  // Waits until n bytes have arrived or `bits` bit times have passed.
  bool receive(size_t n, long bits, std::vector<uint8_t>& out) {
    for (long i = 0; received_.size() < n && i < bits * cpb_; ++i) tick();
    // A little longer, so that an unexpected extra byte is caught by the next check.
    out.assign(received_.begin(), received_.begin() + static_cast<std::ptrdiff_t>(std::min(n, received_.size())));
    received_.erase(received_.begin(), received_.begin() + static_cast<std::ptrdiff_t>(out.size()));
    return out.size() == n;
  }

  size_t pending() const { return received_.size(); }
  void dropPending() { received_.clear(); }
  uint64_t badStops() const { return badStops_; }
  uint64_t ticks() const { return ticks_; }
  bool errorPin() { return m_.error(); }

private:
  UartModel& m_;
  long cpb_;
  uint64_t ticks_ = 0, badStops_ = 0;
  bool prevTx_ = true, inFrame_ = false;
  long count_ = 0;
  int bit_ = 0;
  uint8_t shift_ = 0;
  std::deque<uint8_t> received_;
};

i128 decode(const std::vector<uint8_t>& bytes, size_t at, const UartRegister& r) {
  uint64_t u = 0;
  for (int b = 0; b < r.bytes; ++b) u |= static_cast<uint64_t>(bytes[at + static_cast<size_t>(b)]) << (8 * b);
  return fromRaw(u, 8 * r.bytes, r.isSigned);
}

void encode(std::vector<uint8_t>& out, i128 v, const UartRegister& r) {
  uint64_t u = rawBits(v, 64);
  for (int b = 0; b < r.bytes; ++b) out.push_back(static_cast<uint8_t>(u >> (8 * b)));
}

class UartHarness {
public:
  UartHarness(const Options& o, const UartModelInfo& info, const Program& p, const UartRegisterMap& map, long cpb)
      : o_(o), info_(info), p_(p), map_(map), cpb_(cpb), ev_(p) {
    for (const UartRegister& r : map.inputs) inBytes_ += static_cast<size_t>(r.bytes);
    for (const UartRegister& r : map.outputs) outBytes_ += static_cast<size_t>(r.bytes);
  }

  int run(UartModel& m) {
    Line line(m, cpb_);
    // Power-on reset and a quiet line first.
    line.idleBits(20);
    // The header: magic, version, signature.
    std::vector<uint8_t> hdr;
    if (!read(line, kUartAddrMagic, 10, hdr)) return finish(line, "the header registers could not be read");
    uint32_t sig = static_cast<uint32_t>(hdr[2]) | static_cast<uint32_t>(hdr[3]) << 8 |
                   static_cast<uint32_t>(hdr[4]) << 16 | static_cast<uint32_t>(hdr[5]) << 24;
    if (hdr[0] != kUartMagic || hdr[1] != kUartProtocolVersion || sig != map_.signature ||
        hdr[8] != (map_.inputs.size() & 0xFF) || hdr[9] != (map_.outputs.size() & 0xFF)) {
      std::cerr << fmt::format(
          "gapps cosim: error: the circuit's header is magic 0x{:02X}, version {}, signature 0x{:08X}, {} inputs, {} "
          "outputs; the program's register map has 0x{:02X}, {}, 0x{:08X}, {}, {} (a model of another layout)\n",
          hdr[0], hdr[1], sig, hdr[8], hdr[9], kUartMagic, kUartProtocolVersion, map_.signature, map_.inputs.size(),
          map_.outputs.size());
      return 1;
    }
    const VectorSource src(p_.inputs(), o_.seed, o_.vectors);
    std::vector<i128> in;
    EvalResult r;
    // Before the first commit the circuit's inputs are all 0.
    std::vector<i128> zeros(p_.inputs().size(), 0);
    EvalResult prev = ev_.run(zeros);
    uint8_t commits = hdr[7];
    for (uint64_t v = 0; v < o_.vectors; ++v) {
      if (v % 7 == 3) {
        malformed(line, v, prev, commits);
        ++malformedSent_;
      }
      src.at(v, in);
      ev_.run(in, r);
      std::vector<uint8_t> data;
      for (size_t i = 0; i < in.size(); ++i) encode(data, in[i], map_.inputs[i]);
      if (!update(line, data)) {
        mismatch(v, "the update frame was not acknowledged", line);
        continue;
      }
      ++commits;
      checkOutputs(line, v, r, "after the update");
      if (v % 16 == 0) {
        std::vector<uint8_t> back;
        if (!read(line, kUartInputBase, inBytes_, back)) mismatch(v, "the input registers could not be read", line);
        else {
          size_t at = 0;
          for (size_t i = 0; i < in.size(); ++i) {
            const UartRegister& reg = map_.inputs[i];
            i128 want = fromRaw(rawBits(in[i], reg.width), reg.width, reg.isSigned);
            i128 got = decode(back, at, reg);
            if (got != want)
              mismatch(v, fmt::format("input register '{}' reads back {}, written {}", reg.name, toString(got),
                                      toString(want)),
                       line);
            at += static_cast<size_t>(reg.bytes);
          }
        }
        std::vector<uint8_t> cnt;
        if (!read(line, kUartAddrCommits, 1, cnt) || cnt[0] != commits)
          mismatch(v, fmt::format("the commit counter reads {}, {} commits were sent", cnt.empty() ? -1 : cnt[0], commits),
                   line);
      }
      prev = r;
    }
    return finish(line, "");
  }

private:
  // 'R' frame: ACK and n bytes (n <= 255 a frame).
  bool read(Line& line, uint16_t addr, size_t n, std::vector<uint8_t>& out) {
    out.clear();
    while (n > 0) {
      uint8_t k = static_cast<uint8_t>(std::min<size_t>(n, 255));
      line.send({kUartCmdRead, static_cast<uint8_t>(addr & 0xFF), static_cast<uint8_t>(addr >> 8), k});
      std::vector<uint8_t> got;
      // 10 bits a byte and the few clocks between bytes the transmitter takes: 11 bit times a byte.
      if (!line.receive(1u + k, 11L * (k + 1) + 40, got) || got[0] != kUartAck) return false;
      out.insert(out.end(), got.begin() + 1, got.end());
      n -= k;
      addr = static_cast<uint16_t>(addr + k);
    }
    return true;
  }

  bool expectAck(Line& line) {
    std::vector<uint8_t> got;
    return line.receive(1, 40, got) && got[0] == kUartAck;
  }

  // One 'U' frame, or 'W' frames and a 'C' when the inputs need more than 255 bytes.
  bool update(Line& line, const std::vector<uint8_t>& data) {
    auto frame = [&](uint8_t cmd, uint16_t addr, size_t from, size_t n) {
      std::vector<uint8_t> f = {cmd, static_cast<uint8_t>(addr & 0xFF), static_cast<uint8_t>(addr >> 8),
                                static_cast<uint8_t>(n)};
      f.insert(f.end(), data.begin() + static_cast<std::ptrdiff_t>(from),
               data.begin() + static_cast<std::ptrdiff_t>(from + n));
      line.send(f);
      return expectAck(line);
    };
    if (data.size() <= 255) return frame(kUartCmdUpdate, kUartInputBase, 0, data.size());
    for (size_t at = 0; at < data.size(); at += 255)
      if (!frame(kUartCmdWrite, static_cast<uint16_t>(kUartInputBase + at), at, std::min<size_t>(255, data.size() - at)))
        return false;
    line.send({kUartCmdCommit});
    return expectAck(line);
  }

  void checkOutputs(Line& line, uint64_t v, const EvalResult& r, const char* when) {
    std::vector<uint8_t> out;
    if (!read(line, kUartOutputBase, outBytes_, out)) {
      mismatch(v, fmt::format("the output registers could not be read {}", when), line);
      return;
    }
    size_t at = 0;
    std::string diff;
    for (size_t f = 0; f < map_.outputs.size(); ++f) {
      const UartRegister& reg = map_.outputs[f];
      i128 want = f < p_.fields().size() ? r.fields[f] : (r.error ? 1 : 0);
      i128 got = decode(out, at, reg);
      if (got != want)
        diff += fmt::format("{}{}: expected {}, read {}", diff.empty() ? "" : "; ", reg.name, toString(want),
                            toString(got));
      at += static_cast<size_t>(reg.bytes);
    }
    if (line.errorPin() != r.error)
      diff += fmt::format("{}the error pin is {}, expected {}", diff.empty() ? "" : "; ", line.errorPin(), r.error);
    if (!diff.empty()) mismatch(v, fmt::format("{}: {}", when, diff), line);
  }

  void malformed(Line& line, uint64_t v, const EvalResult& prev, uint8_t commits) {
    int kind = static_cast<int>((v / 7) % 4);
    std::vector<uint8_t> got;
    const long settle = o_.timeoutBits + 20;
    const char* what = "";
    switch (kind) {
      case 0: {
        what = "an unknown command";
        uint8_t bad = static_cast<uint8_t>(0x80 + v % 0x7F);
        line.sendByte(bad);
        if (!line.receive(1, 40, got) || got[0] != kUartNak)
          mismatch(v, fmt::format("the unknown command 0x{:02X} was not answered NAK", bad), line);
        line.idleBits(settle);
        break;
      }
      case 1: {
        what = "a bad stop bit";
        line.sendByte(kUartCmdUpdate);
        line.send({static_cast<uint8_t>(kUartInputBase & 0xFF), static_cast<uint8_t>(kUartInputBase >> 8),
                   static_cast<uint8_t>(std::min<size_t>(inBytes_, 255))});
        line.sendByte(0x5A, true);
        for (size_t i = 1; i < std::min<size_t>(inBytes_, 255); ++i) line.sendByte(static_cast<uint8_t>(0xC3 ^ i));
        line.idleBits(settle);
        break;
      }
      case 2: {
        what = "a short frame";
        line.send({kUartCmdUpdate, static_cast<uint8_t>(kUartInputBase & 0xFF),
                   static_cast<uint8_t>(kUartInputBase >> 8), static_cast<uint8_t>(std::min<size_t>(inBytes_, 255))});
        for (size_t i = 0; i + 1 < std::min<size_t>(inBytes_, 255) && i < 3; ++i) line.sendByte(0xA5);
        line.idleBits(settle);
        break;
      }
      default:
        what = "a break";
        line.hold(false, 20 * cpb_);
        line.idleBits(settle);
        break;
    }
    if (line.pending() > 0) {
      mismatch(v, fmt::format("after {}: {} unexpected reply byte(s)", what, line.pending()), line);
      line.dropPending();
    }
    checkOutputs(line, v, prev, fmt::format("after {} (nothing may have been committed)", what).c_str());
    std::vector<uint8_t> cnt;
    if (!read(line, kUartAddrCommits, 1, cnt) || cnt[0] != commits)
      mismatch(v, fmt::format("after {}: the commit counter moved", what), line);
  }

  void mismatch(uint64_t v, const std::string& what, Line& line) {
    ++mismatches_;
    if (mismatches_ <= static_cast<uint64_t>(o_.show)) {
      std::vector<i128> in;
      std::string ins;
      VectorSource(p_.inputs(), o_.seed, o_.vectors).at(v, in);
      for (size_t i = 0; i < in.size(); ++i) ins += fmt::format("{}{}={}", i ? " " : "", p_.inputs()[i].name, toString(in[i]));
      std::cout << fmt::format("mismatch {}: vector {} ({}): {}\n  inputs    {}\n", mismatches_, v,
                               fmt::format("clock {}", line.ticks()), what, ins);
    }
    line.idleBits(o_.timeoutBits + 20);  // resynchronize before going on
    line.dropPending();
  }

  int finish(Line& line, const std::string& fatal) {
    if (!fatal.empty()) {
      std::cerr << "gapps cosim: error: " << fatal << "\n";
      return 1;
    }
    if (line.badStops() > 0) ++mismatches_;
    std::cout << fmt::format("cosim {} ({} selector, serial {} baud, {} clocks per bit): {} vectors, {} mismatches\n",
                             info_.top, info_.selector, o_.baud, cpb_, o_.vectors, mismatches_);
    std::cout << fmt::format(
        "  every vector written with one commit ('U', or 'W' frames and 'C') and its outputs read back over the line, "
        "bit by bit; {} malformed "
        "frames (unknown command, bad stop bit, short frame, break) ignored as documented; {} clock cycles, {} "
        "bytes from the circuit with a bad stop bit\n",
        malformedSent_, line.ticks(), line.badStops());
    return mismatches_ ? 1 : 0;
  }

  const Options& o_;
  const UartModelInfo& info_;
  const Program& p_;
  const UartRegisterMap& map_;
  const long cpb_;
  Evaluator ev_;
  size_t inBytes_ = 0, outBytes_ = 0;
  uint64_t mismatches_ = 0, malformedSent_ = 0;
};

}  // namespace

int uartHarnessMain(int argc, char** argv, const UartModelInfo& info, UartModelFactory make) {
  Options o;
  CLI::App app{fmt::format("gapps serial-interface harness for '{}': the Verilated {} driven bit by bit against the "
                           "reference evaluator; run by `gapps cosim --interface uart`",
                           info.module, info.top)};
  addProgramOptions(app, o.program);
  app.add_option("--vectors", o.vectors, "input vectors (default 1000)");
  app.add_option("--seed", o.seed, "seed of the random vectors (default 1)");
  app.add_option("--show", o.show, "mismatches printed in full (default 5)");
  app.add_option("--baud", o.baud, "the baud rate the model was built for")->required();
  app.add_option("--clock-hz", o.clockHz, "the clock frequency the model was built for")->required();
  app.add_option("--uart-timeout", o.timeoutBits, "the frame timeout the model was built for")->required();
  if (auto rc = parseCommandLine(app, argc, argv)) return *rc;
  if (o.baud != info.baud || o.clockHz != info.clockHz || o.timeoutBits != info.timeoutBits) {
    std::cerr << "gapps cosim: error: the model was built for other serial parameters\n";
    return 1;
  }
  long cpb = 0;
  if (std::string e = uartClocksPerBit(o.clockHz, o.baud, &cpb); !e.empty()) {
    std::cerr << "gapps cosim: error: " << e << "\n";
    return 2;
  }
  CompiledProgram c = compileHarnessProgram(o.program);
  if (!c.ok()) return 1;
  std::vector<Diagnostic> errs;
  VerilogNames names = assignVerilogNames(c.design(), c.sources(), &errs);
  UartRegisterMap map;
  std::string err = errs.empty() ? uartRegisterMap(c.design(), names, map) : "the program's names are not Verilog";
  if (!err.empty() || names.module != info.module) {
    std::cerr << fmt::format("gapps cosim: error: {}: {}\n", o.program.file,
                             err.empty() ? "the model was not built from this program" : err);
    return 1;
  }
  std::unique_ptr<UartModel> m = make();
  UartHarness h(o, info, c.design(), map, cpb);
  return h.run(*m);
}

}  // namespace gapps::sim
