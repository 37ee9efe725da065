#pragma once
/// \file
/// MJCF default classes and the attributes of one element as MuJoCo resolves them: the element's
/// own value, else its class's (`class`, else the nearest `childclass`, else "main"), with every
/// attribute either used, listed in the load report, or refused. Internal.

#include <partrace/mjcf/detail/xml_source.hpp>

#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

namespace partrace::mjcf::detail {

/// The element kind a default applies to: actuator shortcuts share one ("actuator").
inline std::string default_kind(std::string_view tag) {
  if (tag == "motor" || tag == "position" || tag == "velocity" || tag == "general" || tag == "cylinder" ||
      tag == "muscle" || tag == "damper" || tag == "adhesion" || tag == "intvelocity") {
    return "actuator";
  }
  return std::string(tag);
}

/// One default class: per element kind, attribute -> value, inherited values included.
struct DefaultClass {
  std::map<std::string, std::map<std::string, std::string>> values;  ///< kind -> attribute -> value
};

/// Attributes every MJCF element may carry that only affect rendering or bookkeeping.
inline bool is_visual_attribute(std::string_view attribute) {
  static const std::set<std::string_view> visual{"rgba", "material", "user", "hfield", "texture", "fitscale", "fovy", "mode",
                                                 "target", "class", "childclass", "group"};
  return visual.count(attribute) > 0;
}

/// MuJoCo's soft-constraint and contact-margin attributes, meaningless for rigid contact.
inline bool is_soft_constraint_attribute(std::string_view attribute) {
  static const std::set<std::string_view> soft{"solref", "solimp", "solmix", "margin", "gap", "solreflimit", "solimplimit",
                                               "solreffriction", "solimpfriction"};
  return soft.count(attribute) > 0;
}

/// The attributes of one element with MuJoCo's default resolution. Call `finish` after reading
/// everything the loader uses: what is left is reported (visual, soft constraints) or refused.
class Attributes {
 public:
  Attributes(const Element& element, const XmlSource& source, const DefaultClass* defaults, LoadReport& report)
      : element_(element), source_(source), report_(report), kind_(default_kind(element.Name())) {
    if (defaults != nullptr) {
      const auto found = defaults->values.find(kind_);
      if (found != defaults->values.end()) defaults_ = &found->second;
    }
  }

  /// The element, for messages: "geom 'torso'".
  std::string who() const { return describe(element_); }
  /// Where the element is.
  SourceLocation where() const { return source_.where(element_); }

  /// Throws a LoadError about this element.
  [[noreturn]] void fail(const std::string& problem) const { throw LoadError(where(), who(), problem); }

  /// The attribute's text (own, else the default class's), or nullopt.
  std::optional<std::string> text(const std::string& name) {
    used_.insert(name);
    if (const char* own = element_.Attribute(name.c_str())) return std::string(own);
    if (defaults_ != nullptr) {
      const auto found = defaults_->find(name);
      if (found != defaults_->end()) return found->second;
    }
    return std::nullopt;
  }

  /// True when the attribute is given (own or by default).
  bool has(const std::string& name) {
    const bool given = text(name).has_value();
    used_.erase(name);
    return given;
  }

  /// Between `minimum` and `maximum` numbers, or nullopt when absent; throws on bad text.
  std::optional<std::vector<double>> numbers(const std::string& name, std::size_t minimum, std::size_t maximum) {
    const auto value = text(name);
    if (!value) return std::nullopt;
    const auto parsed = parse_numbers(*value);
    if (!parsed || parsed->size() < minimum || parsed->size() > maximum) {
      std::ostringstream expected;
      expected << (minimum == maximum ? std::to_string(minimum) : std::to_string(minimum) + " to " + std::to_string(maximum))
               << " finite numbers";
      fail("attribute " + name + "=\"" + *value + "\" must be " + expected.str());
    }
    return parsed;
  }

  /// One number, or `fallback` when absent.
  double number(const std::string& name, double fallback) {
    const auto values = numbers(name, 1, 1);
    return values ? (*values)[0] : fallback;
  }

  /// Three numbers, or `fallback` when absent.
  Vector3 vector3(const std::string& name, const Vector3& fallback) {
    const auto values = numbers(name, 3, 3);
    return values ? Vector3((*values)[0], (*values)[1], (*values)[2]) : fallback;
  }

  /// An integer, or `fallback` when absent.
  int integer(const std::string& name, int fallback) {
    const double value = number(name, fallback);
    if (value != static_cast<int>(value)) fail("attribute " + name + " must be an integer, got " + std::to_string(value));
    return static_cast<int>(value);
  }

  /// One of `choices`, or `fallback` when absent.
  std::string keyword(const std::string& name, std::initializer_list<std::string_view> choices, const std::string& fallback) {
    const auto value = text(name);
    if (!value) return fallback;
    std::string listed;
    for (std::string_view choice : choices) {
      if (*value == choice) return *value;
      listed += (listed.empty() ? "" : ", ") + std::string(choice);
    }
    fail("attribute " + name + "=\"" + *value + "\" must be one of " + listed);
  }

  /// "true"/"false" (or "auto", read as `automatic`): 1, 0 or `automatic`.
  int tristate(const std::string& name, int automatic) {
    const std::string value = keyword(name, {"true", "false", "auto"}, "auto");
    return value == "true" ? 1 : value == "false" ? 0 : automatic;
  }

  /// A number that partrace supports only at `supported` (e.g. frictionloss 0): refuses others.
  void require_value(const std::string& name, double supported, const std::string& why) {
    const auto values = numbers(name, 1, 8);
    if (!values) return;
    for (double value : *values) {
      if (value != supported) fail("attribute " + name + "=\"" + *text(name) + "\" is not supported: " + why);
    }
  }

  /// Reports the element's remaining own attributes: visual and soft-constraint ones go into the
  /// load report; `also_ignored` are ignored too; any other one is refused.
  void finish(std::initializer_list<std::string_view> also_ignored = {}) {
    for (const tinyxml2::XMLAttribute* attribute = element_.FirstAttribute(); attribute != nullptr; attribute = attribute->Next()) {
      const std::string name = attribute->Name();
      if (used_.count(name) > 0 || name == "name") continue;
      bool ignored = is_visual_attribute(name) || is_soft_constraint_attribute(name);
      for (std::string_view other : also_ignored) ignored = ignored || name == other;
      if (!ignored) fail("attribute " + name + " is not supported by partrace's MJCF loader");
      if (name != "class" && name != "childclass") report_.ignored_attributes[kind_ + "." + name] += 1;
    }
    // What the element's default class gives and the loader did not use counts the same way
    // (actuator shortcuts share one default, so another shortcut's gains are passed over).
    if (defaults_ == nullptr) return;
    for (const auto& [name, value] : *defaults_) {
      if (used_.count(name) > 0 || element_.Attribute(name.c_str()) != nullptr) continue;
      bool ignored = is_visual_attribute(name) || is_soft_constraint_attribute(name) || kind_ == "actuator";
      for (std::string_view other : also_ignored) ignored = ignored || name == other;
      if (!ignored) fail("attribute " + name + "=\"" + value + "\" (from its default class) is not supported by partrace's MJCF loader");
      if (kind_ != "actuator") report_.ignored_attributes[kind_ + "." + name] += 1;
    }
  }

 private:
  const Element& element_;
  const XmlSource& source_;
  LoadReport& report_;
  std::string kind_;
  const std::map<std::string, std::string>* defaults_ = nullptr;
  std::set<std::string> used_;
};

}  // namespace partrace::mjcf::detail
