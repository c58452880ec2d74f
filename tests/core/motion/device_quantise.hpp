// SPDX-License-Identifier: MIT
/// @file
/// @brief What the devices' wire formats do to a reading, for the round-trip tests: each reading
///        goes through the real codecs, the emulator's direction then the driver's (quantise →
///        record bytes → decoder → scale), so the round trip measures exactly what a Flock record
///        and an ISCAN packet carry.
#pragma once

#include <stdexcept>

#include "core/body/inputs.hpp"
#include "drivers/eyetracker/iscan.hpp"
#include "drivers/eyetracker/sample.hpp"
#include "drivers/flock_of_birds/codec.hpp"

namespace director::motion::testing {

enum class FlockFormat { PositionAngles, PositionMatrix };

// A bird sample as the host decodes it from one record of `format` at
// `fullScale` inches (flock spec §4.1 word packing, §5.1–§5.3 scaling).
inline body::BirdSample throughFlock(const body::BirdSample& s, FlockFormat format,
                                     double fullScale) {
  fob::RecordShape shape;
  shape.format = format == FlockFormat::PositionAngles ? fob::Format::PositionAngles
                                                       : fob::Format::PositionMatrix;
  fob::RecordValues sent;
  const body::Vec3 p = s.positionInch();
  sent.positionIn = {p[0], p[1], p[2]};
  const body::Vec3 a = s.flockAnglesDeg();
  sent.angles = {a[0], a[1], a[2]};
  const body::Mat3 M = s.flockMatrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) sent.matrix[static_cast<std::size_t>(r * 3 + c)] = M(r, c);
  }
  bytes::Bytes wire;
  fob::encodeRecord(shape, fob::quantise(shape.layout(), sent, fullScale), {}, wire);

  fob::RecordDecoder decoder;
  decoder.setExpected({fob::ExpectedRecord{shape, 0}});
  for (const fob::DecodeEvent& ev : decoder.feed(wire, s.measuredAt)) {
    if (ev.kind != fob::DecodeEvent::Kind::Record) continue;
    const fob::RecordValues got = fob::scale(shape.layout(), ev.record.words, fullScale);
    const body::Vec3 position(got.positionIn[0], got.positionIn[1], got.positionIn[2]);
    if (format == FlockFormat::PositionAngles) {
      return body::BirdSample::fromAngles(position, body::LengthUnit::Inch, got.angles.azimuthDeg,
                                          got.angles.elevationDeg, got.angles.rollDeg,
                                          s.measuredAt);
    }
    body::Mat3 received;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) received(r, c) = got.matrix[static_cast<std::size_t>(r * 3 + c)];
    }
    return body::BirdSample::fromFlockMatrix(position, body::LengthUnit::Inch, received,
                                             s.measuredAt);
  }
  throw std::logic_error("the Flock decoder did not return the record the encoder wrote");
}

// An eye sample as the host decodes it from one ISCAN Raw Binary packet of
// the default layout (eyetracker spec §2.3: words of 0.1 px; §2.6: all
// zero for loss of track).
inline body::EyeSample throughIscan(const body::EyeSample& s) {
  const eye::IscanLayout layout;  // pupil H/V, CR H/V
  eye::IscanPacket packet;
  packet.count = static_cast<std::uint8_t>(layout.channels().size());
  if (s.tracking) {
    const double value[] = {s.pupilH, s.pupilV, s.crH, s.crV};
    for (std::size_t i = 0; i < packet.count; ++i) {
      packet.words[i] = eye::iscanWordFromValue(layout.channels()[i], value[i]);
    }
  }
  eye::IscanDecoder decoder(layout);
  std::vector<eye::IscanFrame> frames;
  // A second header marks the end of the first packet for the decoder.
  bytes::Bytes wire = eye::encodeIscanPacket(packet);
  eye::encodeIscanPacket(packet, wire);
  decoder.feed(wire, s.measuredAt, frames);
  if (frames.empty()) throw std::logic_error("the ISCAN decoder returned no packet");
  const eye::EyeSample got = eye::sampleFromIscan(layout, frames.front().packet);
  body::EyeSample q;
  q.measuredAt = s.measuredAt;
  q.tracking = !got.lossOfTrack;
  if (q.tracking) {
    q.pupilH = got.pupil->h;
    q.pupilV = got.pupil->v;
    q.crH = got.cornealReflection->h;
    q.crV = got.cornealReflection->v;
  }
  return q;
}

}  // namespace director::motion::testing
