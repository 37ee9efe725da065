#pragma once
/// \file
/// The XML side of the MJCF loader: the parsed documents (the file and everything it includes),
/// where each element was read, children with `<include>` expanded in place, and attribute values
/// read as numbers with errors that name file, line, element and attribute. Internal.

#include <partrace/math/frames.hpp>
#include <partrace/mjcf/load_error.hpp>

#include <tinyxml2.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::mjcf::detail {

using Element = tinyxml2::XMLElement;

/// "tag 'name'" or just "tag" for an element without a name, for messages.
inline std::string describe(const Element& element) {
  const char* name = element.Attribute("name");
  return name != nullptr ? std::string(element.Name()) + " '" + name + "'" : std::string(element.Name());
}

/// Owns the parsed documents of one model: the main file and each included file.
class XmlSource {
 public:
  /// Parses `path`; throws LoadError if it cannot be read or is not well-formed XML, or if its
  /// root is not <mujoco>.
  const Element& open_main(const std::string& path) {
    directory_ = std::filesystem::path(path).parent_path();
    const Element& root = open(path, SourceLocation{path, 0});
    if (std::string_view(root.Name()) != "mujoco") {
      throw LoadError(where(root), root.Name(), "the root element must be <mujoco>, not <" + std::string(root.Name()) + ">");
    }
    return root;
  }

  /// Where `element` was read.
  SourceLocation where(const Element& element) const {
    for (std::size_t i = 0; i < documents_.size(); ++i) {
      if (element.GetDocument() == documents_[i].get()) return {paths_[i], element.GetLineNum()};
    }
    return {"?", element.GetLineNum()};
  }

  /// The child elements of `parent`, with each <include file="..."/> replaced by the children of
  /// the included file's root (MuJoCo resolves the file against the main file's folder).
  std::vector<const Element*> children(const Element& parent) {
    std::vector<const Element*> result;
    for (const Element* child = parent.FirstChildElement(); child != nullptr; child = child->NextSiblingElement()) {
      if (std::string_view(child->Name()) != "include") {
        result.push_back(child);
        continue;
      }
      const char* file = child->Attribute("file");
      if (file == nullptr) throw LoadError(where(*child), "include", "needs a file attribute");
      const std::filesystem::path included = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : directory_ / file;
      for (const std::string& open_path : paths_) {
        if (open_path == included.string()) throw LoadError(where(*child), "include", "includes '" + included.string() + "' a second time");
      }
      const Element& root = open(included.string(), where(*child));
      for (const Element* grandchild : children(root)) result.push_back(grandchild);
    }
    return result;
  }

  /// The folder of the main file.
  const std::filesystem::path& directory() const { return directory_; }

 private:
  const Element& open(const std::string& path, const SourceLocation& from) {
    auto document = std::make_unique<tinyxml2::XMLDocument>();
    const tinyxml2::XMLError status = document->LoadFile(path.c_str());
    if (status == tinyxml2::XML_ERROR_FILE_NOT_FOUND || status == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
        status == tinyxml2::XML_ERROR_FILE_READ_ERROR) {
      throw LoadError(from, "file '" + path + "'", "cannot be read");
    }
    if (status != tinyxml2::XML_SUCCESS) {
      throw LoadError({path, document->ErrorLineNum()}, "XML", std::string("malformed: ") + document->ErrorStr());
    }
    const Element* root = document->RootElement();
    if (root == nullptr) throw LoadError({path, 0}, "XML", "the file has no root element");
    documents_.push_back(std::move(document));
    paths_.push_back(path);
    return *root;
  }

  std::filesystem::path directory_;
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> documents_;
  std::vector<std::string> paths_;
};

/// Reads whitespace-separated numbers from `text`; nullopt if any token is not a finite number.
inline std::optional<std::vector<double>> parse_numbers(std::string_view text) {
  std::vector<double> numbers;
  std::string buffer(text);
  const char* cursor = buffer.c_str();
  while (true) {
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\n' || *cursor == '\r') ++cursor;
    if (*cursor == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(cursor, &end);
    if (end == cursor || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
    if (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r') return std::nullopt;
    numbers.push_back(value);
    cursor = end;
  }
  return numbers;
}

}  // namespace partrace::mjcf::detail
