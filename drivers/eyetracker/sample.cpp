// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements sample.hpp: What the eye-tracker driver delivers.
#include "drivers/eyetracker/sample.hpp"

namespace director::eye {

std::string_view eyeProtocolName(EyeProtocol protocol) {
  return protocol == EyeProtocol::Iscan ? "iscan" : "asl";
}

std::optional<EyeProtocol> parseEyeProtocol(std::string_view name) {
  if (name == "iscan") return EyeProtocol::Iscan;
  if (name == "asl") return EyeProtocol::Asl;
  return std::nullopt;
}

link::LineSettings defaultLineSettings(EyeProtocol protocol) {
  return link::serial8N1(protocol == EyeProtocol::Iscan ? 115200 : 57600);
}

std::optional<EyeVector> EyeSample::gazeSignal() const {
  if (lossOfTrack) return std::nullopt;
  if (pupilMinusCr) return pupilMinusCr;
  if (pupil) return pupil;
  return pointOfGaze;
}

EyeSample sampleFromIscan(const IscanLayout& layout, const IscanPacket& packet) {
  EyeSample sample;
  sample.protocol = EyeProtocol::Iscan;
  sample.raw = packet;
  sample.lossOfTrack = iscanIsLossOfTrack(layout, packet);  // §2.6

  auto value = [&](IscanParameter p) -> std::optional<double> {
    const auto i = layout.indexOf(p);
    if (!i || *i >= packet.count) return std::nullopt;
    return iscanValueFromWord(p, packet.words[*i]);
  };
  auto pair = [&](IscanParameter h, IscanParameter v) -> std::optional<EyeVector> {
    const auto hv = value(h);
    const auto vv = value(v);
    if (!hv || !vv) return std::nullopt;
    return EyeVector{*hv, *vv};
  };

  if (const auto m = value(IscanParameter::SerIn0)) sample.marker = static_cast<std::uint8_t>(*m);
  if (sample.lossOfTrack) return sample;

  sample.pupil = pair(IscanParameter::PupilH, IscanParameter::PupilV);
  sample.cornealReflection = pair(IscanParameter::CrH, IscanParameter::CrV);
  sample.pupilMinusCr = pair(IscanParameter::PcrH, IscanParameter::PcrV);
  if (!sample.pupilMinusCr && sample.pupil && sample.cornealReflection) {
    // §2.6: the P-CR vector, in px (pype does the same on raw tenths).
    sample.pupilMinusCr = EyeVector{sample.pupil->h - sample.cornealReflection->h,
                                    sample.pupil->v - sample.cornealReflection->v};
  }
  sample.pupilDiameter = value(IscanParameter::PupilDiameter);
  return sample;
}

EyeSample sampleFromAsl(const AslRecord& record) {
  EyeSample sample;
  sample.protocol = EyeProtocol::Asl;
  sample.raw = record;
  sample.frameNumber = record.frame;
  sample.aslItem5 = record.item5;
  // Our choice (§8 q3 leaves ASL status open): no pupil, no track.
  sample.lossOfTrack = record.pupil <= 0;
  if (sample.lossOfTrack) return sample;
  sample.pupilDiameter = record.pupil;
  sample.pointOfGaze =
      EyeVector{static_cast<double>(record.horz), static_cast<double>(record.vert)};
  return sample;
}

}  // namespace director::eye
