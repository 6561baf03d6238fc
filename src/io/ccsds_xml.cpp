// CCSDS OEM and AEM in XML, read with pugixml (io/ccsds_xml.hpp).

#include "strapdown/errors.hpp"
#include "strapdown/io/ccsds_xml.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace strapdown::io {

namespace detail {
namespace {

/// An element's name without its namespace prefix.
std::string local_name(const pugi::xml_node& n) {
  const std::string s = n.name();
  const std::size_t colon = s.find(':');
  return colon == std::string::npos ? s : s.substr(colon + 1);
}

pugi::xml_node child_named(const pugi::xml_node& n, const std::string& name) {
  for (pugi::xml_node c : n.children())
    if (c.type() == pugi::node_element && local_name(c) == name) return c;
  return {};
}

/// The element's text, trimmed.
std::string text_of(const pugi::xml_node& n) {
  std::string s = n.child_value();
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// The KVN text of an XML message and, for each of its lines, the XML line
/// it came from.
class XmlToKvn {
 public:
  XmlToKvn(const std::string& xml, std::string name) : name_(std::move(name)) {
    for (std::size_t k = 0; k < xml.size(); ++k)
      if (xml[k] == '\n') newlines_.push_back(k);
  }

  int line_at(std::ptrdiff_t offset) const {
    return int(std::lower_bound(newlines_.begin(), newlines_.end(), std::size_t(std::max<std::ptrdiff_t>(offset, 0))) -
               newlines_.begin()) + 1;
  }
  int line_of(const pugi::xml_node& n) const { return line_at(n.offset_debug()); }

  void add(const std::string& kvn_line, const pugi::xml_node& from) {
    text += kvn_line + "\n";
    lines.push_back(line_of(from));
  }

  [[noreturn]] void fail(const pugi::xml_node& at, const std::string& message) const {
    throw ConfigError(name_, line_of(at), 1, message);
  }

  std::string text;
  std::vector<int> lines;

 private:
  std::string name_;
  std::vector<std::size_t> newlines_;
};

/// Numbers of an AEM attitudeState child (or an OEM stateVector): its
/// leaf elements in document order after EPOCH, the quaternion's named
/// components put in the KVN order (Q1 Q2 Q3 QC, and so their _DOT). The
/// `angle` attributes of rotation1..3 are collected in `axes`.
void leaves(const pugi::xml_node& n, std::vector<std::pair<std::string, std::string>>& out, std::string& axes) {
  for (pugi::xml_node c : n.children()) {
    if (c.type() != pugi::node_element) continue;
    const std::string name = local_name(c);
    if (name == "COMMENT" || name == "EPOCH") continue;
    if (c.first_child().type() == pugi::node_element) {
      leaves(c, out, axes);
      continue;
    }
    if (const pugi::xml_attribute a = c.attribute("angle")) {
      const std::string v = upper(a.value());
      axes += v.empty() ? '?' : v[0];
    }
    out.push_back({name, text_of(c)});
  }
}

std::string kvn_numbers(std::vector<std::pair<std::string, std::string>> v) {
  // Q1 Q2 Q3 QC (and their _DOT), wherever QC stood.
  const auto rank = [](const std::string& s) {
    static const char* order[] = {"Q1", "Q2", "Q3", "QC", "Q1_DOT", "Q2_DOT", "Q3_DOT", "QC_DOT"};
    for (int k = 0; k < 8; ++k)
      if (s == order[k]) return k;
    return -1;
  };
  std::stable_sort(v.begin(), v.end(), [&](const auto& a, const auto& b) {
    const int ra = rank(a.first), rb = rank(b.first);
    return ra >= 0 && rb >= 0 && ra < rb;
  });
  std::string s;
  for (const auto& nv : v) s += " " + nv.second;
  return s;
}

/// The message element (oem or aem) of a document, alone or in an ndm.
pugi::xml_node message_element(const pugi::xml_document& doc, const std::string& kind) {
  pugi::xml_node root = doc.document_element();
  if (local_name(root) == "ndm") root = child_named(root, kind);
  return root && local_name(root) == kind ? root : pugi::xml_node{};
}

/// The XML message as KVN (see XmlToKvn), the KVN parser's messages put
/// back at the XML's lines.
template <typename Parse>
auto parse_xml_message(const std::string& xml, const std::string& name, const std::string& kind, Parse&& parse) {
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(xml.data(), xml.size());
  XmlToKvn out(xml, name);
  if (!ok) throw ConfigError(name, out.line_at(ok.offset), 1, std::string("not well-formed XML: ") + ok.description());
  const pugi::xml_node msg = message_element(doc, kind);
  if (!msg) out.fail(doc.document_element(), "the root element is '" + std::string(doc.document_element().name()) + "', not " + kind + " (or an ndm holding one)");
  const std::string upper_kind = upper(kind);
  out.add("CCSDS_" + upper_kind + "_VERS = " + std::string(msg.attribute("version").value()), msg);
  if (const pugi::xml_node header = child_named(msg, "header"))
    for (pugi::xml_node c : header.children())
      if (c.type() == pugi::node_element && local_name(c) != "COMMENT") out.add(local_name(c) + " = " + text_of(c), c);
  const pugi::xml_node body = child_named(msg, "body");
  if (!body) out.fail(msg, "the " + kind + " has no body");
  for (pugi::xml_node seg : body.children()) {
    if (seg.type() != pugi::node_element || local_name(seg) != "segment") continue;
    const pugi::xml_node meta = child_named(seg, "metadata"), data = child_named(seg, "data");
    if (!meta || !data) out.fail(seg, "a segment needs metadata and data");
    out.add("META_START", meta);
    bool has_sequence = false;
    for (pugi::xml_node c : meta.children()) {
      if (c.type() != pugi::node_element || local_name(c) == "COMMENT") continue;
      has_sequence |= local_name(c) == "EULER_ROT_SEQ";
      if (local_name(c) == "QUATERNION_TYPE") continue;  // the components are named: written Q1 Q2 Q3 QC
      out.add(local_name(c) + " = " + text_of(c), c);
    }
    const bool aem = kind == "aem";
    std::vector<std::pair<std::string, pugi::xml_node>> rows;  // data lines, and their element
    std::string axes;
    for (pugi::xml_node c : data.children()) {
      if (c.type() != pugi::node_element) continue;
      const std::string n = local_name(c);
      if (n == "COMMENT" || n == "covarianceMatrix") continue;
      const pugi::xml_node state = aem ? c.first_child() : c;
      if ((aem && n != "attitudeState") || (!aem && n != "stateVector") || !state)
        out.fail(c, "unexpected element '" + n + "' in the data (expected " + (aem ? "attitudeState" : "stateVector") + ")");
      std::vector<std::pair<std::string, std::string>> v;
      std::string own_axes;
      leaves(state, v, own_axes);
      for (const auto& [leaf, value] : v)
        if (value.empty()) out.fail(state, "the element '" + leaf + "' is empty; a number is expected");
      if (axes.empty()) axes = own_axes;
      const pugi::xml_node epoch = child_named(state, "EPOCH");
      if (!epoch) out.fail(state, "a state has no EPOCH");
      rows.push_back({text_of(epoch) + kvn_numbers(v), state});
    }
    if (aem && !has_sequence && axes.size() == 3) {
      std::string seq;
      for (char a : axes) seq += a == 'X' ? '1' : a == 'Y' ? '2' : a == 'Z' ? '3' : '?';
      out.add("EULER_ROT_SEQ = " + seq, meta);
    }
    if (aem) out.add("QUATERNION_TYPE = LAST", meta);
    out.add("META_STOP", meta);
    if (aem) out.add("DATA_START", data);
    for (const auto& [row, node] : rows) out.add(row, node);
    if (aem) out.add("DATA_STOP", data);
  }
  try {
    return parse(out.text, name);
  } catch (const ConfigError& e) {
    const int line = e.line >= 1 && std::size_t(e.line) <= out.lines.size() ? out.lines[std::size_t(e.line - 1)] : e.line;
    throw ConfigError(name, line, e.line > 0 ? 1 : 0, e.message);
  }
}

}  // namespace
}  // namespace detail

OrbitEphemeris parse_oem_xml(const std::string& xml, const std::string& name) {
  return detail::parse_xml_message(xml, name, "oem", [](const std::string& t, const std::string& n) { return parse_oem(t, n); });
}

AttitudeEphemeris parse_aem_xml(const std::string& xml, const std::string& name) {
  return detail::parse_xml_message(xml, name, "aem", [](const std::string& t, const std::string& n) { return parse_aem(t, n); });
}

}  // namespace strapdown::io
