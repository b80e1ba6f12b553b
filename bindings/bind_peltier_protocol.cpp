// The Peltier serial protocol codec (docs/protocol.md) for Python: CRC, COBS, frames and the
// streaming decoder. Used by the property tests and by anyone inspecting a capture of the line.
#include <stdexcept>
#include <string_view>
#include <string>

#include "bind.hpp"
#include "fracpp/peltier/protocol.hpp"

namespace py = pybind11;
namespace pt = fracpp::peltier;

namespace fracpp::bindings {

namespace {

std::string_view view(const py::bytes& b) { return std::string_view(b); }

const uint8_t* data_of(std::string_view s) { return reinterpret_cast<const uint8_t*>(s.data()); }

py::bytes to_bytes(const uint8_t* p, size_t n) { return py::bytes(reinterpret_cast<const char*>(p), n); }

uint8_t require_byte(int v, const char* name) {
  if (v < 0 || v > 255) {
    throw std::invalid_argument(std::string(name) + " must be in [0, 255], got " + std::to_string(v));
  }
  return static_cast<uint8_t>(v);
}

const char* error_name(pt::DecodeError e) {
  switch (e) {
    case pt::DecodeError::none: return "none";
    case pt::DecodeError::overflow: return "overflow";
    case pt::DecodeError::cobs: return "cobs";
    case pt::DecodeError::too_short: return "too_short";
    case pt::DecodeError::crc: return "crc";
  }
  return "unknown";
}

}  // namespace

void bind_peltier_protocol(py::module_& m) {
  m.attr("PELTIER_PROTOCOL_VERSION") = static_cast<int>(pt::kProtocolVersion);
  m.attr("PELTIER_MAX_FRAME") = static_cast<int>(pt::kMaxFrame);
  m.attr("PELTIER_MAX_PAYLOAD") = static_cast<int>(pt::kMaxPayload);

  m.def(
      "crc16_ccitt_false",
      [](const py::bytes& data) {
        const auto s = view(data);
        return pt::crc16_ccitt_false(data_of(s), s.size());
      },
      py::arg("data"), "CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection) of data.");

  m.def(
      "cobs_encode",
      [](const py::bytes& data) {
        const auto s = view(data);
        std::string out(s.size() + s.size() / 254 + 2, '\0');
        const size_t n = pt::cobs_encode(data_of(s), s.size(), reinterpret_cast<uint8_t*>(out.data()), out.size());
        return py::bytes(out.data(), n);
      },
      py::arg("data"), "COBS encoding of data (Cheshire & Baker 1999), without the 0x00 delimiter.");

  m.def(
      "cobs_decode",
      [](const py::bytes& data) {
        const auto s = view(data);
        if (s.size() == 1 && s[0] == '\x01') return py::bytes("", 0);  // the empty message
        std::string out(s.size(), '\0');
        const size_t n = pt::cobs_decode(data_of(s), s.size(), reinterpret_cast<uint8_t*>(out.data()), out.size());
        if (n == 0) throw std::invalid_argument("data is not a canonical COBS encoding");
        return py::bytes(out.data(), n);
      },
      py::arg("data"),
      "Decode COBS (no delimiter). Raises ValueError unless data is exactly what cobs_encode produces.");

  m.def(
      "encode_frame",
      [](int type, int seq, const py::bytes& payload, int version) {
        const auto s = view(payload);
        if (s.size() > pt::kMaxPayload) {
          throw std::invalid_argument("payload must be at most " + std::to_string(pt::kMaxPayload) + " bytes, got " +
                                      std::to_string(s.size()));
        }
        pt::Frame f{};
        f.version = require_byte(version, "version");
        f.type = require_byte(type, "type");
        f.seq = require_byte(seq, "seq");
        f.length = static_cast<uint8_t>(s.size());
        for (size_t k = 0; k < s.size(); ++k) f.payload[k] = static_cast<uint8_t>(s[k]);
        uint8_t out[pt::kMaxEncoded];
        const size_t n = pt::encode_frame(f, out, sizeof(out));
        return to_bytes(out, n);
      },
      py::arg("type"), py::arg("seq"), py::arg("payload") = py::bytes(""),
      py::arg("version") = static_cast<int>(pt::kProtocolVersion),
      "One frame on the wire: COBS(version | type | seq | payload | CRC, CRC LSB first) + 0x00.");

  py::class_<pt::FrameDecoder>(m, "PeltierFrameDecoder",
                               "The device's and host's streaming frame decoder (bounded buffer, resync on 0x00).")
      .def(py::init<>())
      .def(
          "push",
          [](pt::FrameDecoder& d, const py::bytes& data) {
            const auto s = view(data);
            py::list frames;
            for (char c : s) {
              if (d.push(static_cast<uint8_t>(c))) {
                const pt::Frame& f = d.frame();
                frames.append(py::make_tuple(f.version, f.type, f.seq, to_bytes(f.payload, f.length)));
              }
            }
            return frames;
          },
          py::arg("data"), "Feed bytes; returns the frames completed, each (version, type, seq, payload).")
      .def_property_readonly(
          "errors", [](const pt::FrameDecoder& d) { return d.errors(); }, "Fragments rejected so far.")
      .def_property_readonly(
          "last_error", [](const pt::FrameDecoder& d) { return error_name(d.last_error()); },
          "Why the last fragment was rejected: none, overflow, cobs, too_short or crc.")
      .def("reset", &pt::FrameDecoder::reset);
}

}  // namespace fracpp::bindings
