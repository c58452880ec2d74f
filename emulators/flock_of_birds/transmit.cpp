// SPDX-License-Identifier: MIT
/// @file
/// @brief The emulated flock: each port's transmit queue and its pacing, and what comes in: bytes
/// and modem lines.
#include "emulators/flock_of_birds/flock_impl.hpp"

namespace director::fob::emu {

// --- output ---
void FlockDevice::Impl::enqueue(Port& p, bytes::Bytes data, bool record, Instant notBefore) {
  if (!p.end || data.empty()) return;
  if (!record) counters.replyBytesSent += data.size();
  p.queue.push_back(OutItem{std::move(data), 0, record, notBefore});
  pump(p);
}

bool FlockDevice::Impl::canTransmit(const Port& p) {
  const Unit& owner = *units[static_cast<std::size_t>(p.owner)];
  if (!owner.up() || silent() || !p.dtr) return false;    // §1.4, §11.2: DTR low stops at once
  if (p.xoff && p.queue.front().sent == 0) return false;  // §1.4: XOFF at the end of a record
  return true;
}

void FlockDevice::Impl::pump(Port& p) {
  while (!p.queue.empty()) {
    if (!canTransmit(p)) {
      p.txTimer.cancel();
      return;
    }
    OutItem& item = p.queue.front();
    const Instant now = ex.now();
    const Instant ready =
        p.byteByByte ? std::max(item.notBefore, p.end->transmitIdleAt()) : item.notBefore;
    if (ready > now) {
      p.txTimer.armAt(ready, [this, &p] { pump(p); });
      return;
    }
    const std::size_t n = p.byteByByte ? 1 : item.data.size() - item.sent;
    p.end->write(std::span(item.data).subspan(item.sent, n));
    item.sent += n;
    if (item.sent == item.data.size()) p.queue.pop_front();
  }
}

// --- input ---
void FlockDevice::Impl::onBytes(Port& p, std::span<const std::uint8_t> data) {
  counters.bytesReceived += data.size();
  // §7 error 11, "RS-232 receive overrun or framing error" (WARNING1): the
  // UART's receive FIFO overran while the bird did not read, or a
  // character arrived with a bad stop bit (the host at another baud).
  const link::EndCounters uart = p.end->counters();
  const std::uint64_t uartErrors = uart.bytesDroppedOverflow + uart.framingErrors;
  if (uartErrors > p.uartErrorsSeen) {
    p.uartErrorsSeen = uartErrors;
    Unit& owner = *units[static_cast<std::size_t>(p.owner)];
    if (owner.up() && !silent()) raise(owner, error::kRs232Overrun);
  }
  for (std::size_t i = 0; i < data.size(); ++i) {
    Unit& owner = *units[static_cast<std::size_t>(p.owner)];
    if (!owner.up() || silent() || ex.now() < busyUntil) {
      ++counters.bytesIgnored;
      p.parser.reset();
      continue;
    }
    for (const auto& item : p.parser.feed(data.subspan(i, 1))) handle(p, item);
  }
}

void FlockDevice::Impl::onModem(Port& p, link::ModemControl mc) {
  Unit& owner = *units[static_cast<std::size_t>(p.owner)];
  if (mc.rts && !p.rtsHeld) {
    // §1.1: RTS high holds the bird in standby/reset.
    p.rtsHeld = true;
    endSilence();
    holdReset(owner);
  } else if (!mc.rts && p.rtsHeld) {
    p.rtsHeld = false;
    ++counters.rtsResets;
    startBoot(owner);  // §11.1: power-up sequence on release
  }
  p.dtr = mc.dtr;
  pump(p);
}

void FlockDevice::Impl::endSilence() {
  silentUntil.reset();
  silenceTimer.cancel();
}

}  // namespace director::fob::emu
