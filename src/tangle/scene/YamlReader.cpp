#include "tangle/scene/YamlReader.h"

#include <cmath>
#include <sstream>

namespace tangle::scene {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + (node.Scalar().size() > 60 ? node.Scalar().substr(0, 57) + "..." : node.Scalar()) + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

}  // namespace

YamlField::YamlField(YAML::Node node, std::string path, std::filesystem::path file, int parent_line)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)), parent_line_(parent_line) {}

YamlField YamlField::loadFile(const std::filesystem::path& file) {
  requireInputFile(file);
  try {
    YAML::Node root = YAML::LoadFile(file.string());
    if (!root.IsMap()) throw SceneError(file, 1, "", "expected a map of settings at the top, got " + describe(root));
    return YamlField(root, "", file, 1);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    throw SceneError(file, 0, "", "cannot be read");
  }
}

int YamlField::line() const {
  const YAML::Mark mark = node_.Mark();
  if (mark.is_null() || mark.line < 0) return parent_line_;
  return mark.line + 1;
}

void YamlField::fail(const std::string& message) const { throw SceneError(file_, line(), path_, message); }

void YamlField::requireMap() const {
  if (!node_.IsMap()) fail("expected a map, got " + describe(node_));
}

YamlField YamlField::at(const std::string& key) const {
  if (auto child = find(key)) return *child;
  fail("missing required key '" + key + "'");
}

std::optional<YamlField> YamlField::find(const std::string& key) const {
  requireMap();
  const YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) return std::nullopt;
  return YamlField(child, path_.empty() ? key : path_ + "." + key, file_, line());
}

void YamlField::allowOnly(std::initializer_list<const char*> keys) const {
  requireMap();
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) {
      const YAML::Mark mark = item.first.Mark();
      throw SceneError(file_, mark.is_null() ? line() : mark.line + 1, path_,
                       "keys must be plain names, not lists or maps");
    }
    const std::string key = item.first.as<std::string>();
    bool known = false;
    for (const char* k : keys) known = known || key == k;
    if (!known) {
      std::string list;
      for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
      const YAML::Mark mark = item.first.Mark();
      throw SceneError(file_, mark.is_null() ? line() : mark.line + 1, path_.empty() ? key : path_ + "." + key,
                       "unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }
}

std::string YamlField::string() const {
  if (!node_.IsScalar()) fail("expected a text value, got " + describe(node_));
  return node_.Scalar();
}

double YamlField::number() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describe(node_));
  double value = 0.0;
  if (!YAML::convert<double>::decode(node_, value)) fail("expected a number, got " + describe(node_));
  if (!std::isfinite(value)) fail("expected a finite number, got " + describe(node_));
  return value;
}

double YamlField::positive() const {
  const double v = number();
  if (!(v > 0)) fail("must be positive, got " + node_.Scalar());
  return v;
}

double YamlField::length() const {
  const double v = positive();
  if (v > kMaxLength)
    fail("must be at most " + std::to_string(static_cast<int>(kMaxLength)) + " m, got " + node_.Scalar());
  return v;
}

std::array<double, 3> YamlField::lengthVec3() const {
  const auto v = positiveVec3();
  for (double x : v)
    if (x > kMaxLength) fail("each value must be at most " + std::to_string(static_cast<int>(kMaxLength)) + " m");
  return v;
}

double YamlField::nonNegative() const {
  const double v = number();
  if (v < 0) fail("must not be negative, got " + node_.Scalar());
  return v;
}

int YamlField::integer() const {
  if (!node_.IsScalar()) fail("expected a whole number, got " + describe(node_));
  int value = 0;
  if (!YAML::convert<int>::decode(node_, value)) fail("expected a whole number, got " + describe(node_));
  return value;
}

bool YamlField::boolean() const {
  if (!node_.IsScalar()) fail("expected true or false, got " + describe(node_));
  bool value = false;
  if (!YAML::convert<bool>::decode(node_, value)) fail("expected true or false, got " + describe(node_));
  return value;
}

std::vector<YamlField> YamlField::sequence() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describe(node_));
  std::vector<YamlField> items;
  for (std::size_t i = 0; i < node_.size(); ++i)
    items.emplace_back(node_[i], path_ + "[" + std::to_string(i) + "]", file_, line());
  return items;
}

std::vector<std::pair<std::string, YamlField>> YamlField::members() const {
  requireMap();
  std::vector<std::pair<std::string, YamlField>> items;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) {
      const YAML::Mark mark = item.first.Mark();
      throw SceneError(file_, mark.is_null() ? line() : mark.line + 1, path_,
                       "keys must be plain names, not lists or maps");
    }
    const std::string key = item.first.as<std::string>();
    items.emplace_back(key, YamlField(item.second, path_.empty() ? key : path_ + "." + key, file_, line()));
  }
  return items;
}

std::vector<double> YamlField::numbers(std::size_t count) const {
  if (!node_.IsSequence() || node_.size() != count) {
    std::ostringstream msg;
    msg << "expected a list of " << count << " numbers, got " << describe(node_);
    if (node_.IsSequence()) msg << " of " << node_.size();
    fail(msg.str());
  }
  std::vector<double> values;
  for (const auto& item : sequence()) values.push_back(item.number());
  return values;
}

std::array<double, 2> YamlField::vec2() const {
  const auto v = numbers(2);
  return {v[0], v[1]};
}

std::array<double, 3> YamlField::vec3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> YamlField::positiveVec3() const {
  const auto v = vec3();
  for (double x : v)
    if (!(x > 0)) fail("all three values must be positive");
  return v;
}

std::array<double, 4> YamlField::unitQuaternion() const {
  const auto q = numbers(4);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream msg;
    msg << "quaternion (w, x, y, z) must have norm 1, got " << norm;
    fail(msg.str());
  }
  return {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
}

std::filesystem::path YamlField::filePath() const {
  const std::filesystem::path p(string());
  if (p.empty()) fail("expected a file name");
  return p.is_absolute() ? p : (file_.parent_path() / p).lexically_normal();
}

std::filesystem::path YamlField::existingFile() const {
  const std::filesystem::path p = filePath();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) fail("file not found: " + p.string());
  return p;
}

}  // namespace tangle::scene
