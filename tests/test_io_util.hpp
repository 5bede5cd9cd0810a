// Shared helpers for the rea::io tests (header only; not a test executable itself).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "support/shared_data.hpp"

namespace rea_io_test {

namespace fs = std::filesystem;

inline std::string fixtureDir() { return fs::path(__FILE__).parent_path().string() + "/fixtures/c3d"; }

/// A fresh temporary directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        std::string("rea_io_") + (info ? info->test_suite_name() : "x") + "_" + (info ? info->name() : "y");
    for (auto& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = file(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

 private:
  fs::path path_;
};

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Expects `stmt` to throw rea::io::InputError whose message contains every given fragment.
#define EXPECT_INPUT_ERROR(stmt, ...)                                       \
  do {                                                                      \
    try {                                                                   \
      stmt;                                                                 \
      ADD_FAILURE() << "expected rea::io::InputError from " #stmt;          \
    } catch (const rea::io::InputError& e) {                                \
      for (const std::string& frag : std::vector<std::string>{__VA_ARGS__}) \
        EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)      \
            << "message \"" << e.what() << "\" lacks \"" << frag << "\"";   \
    }                                                                       \
  } while (0)

// --- a minimal JSON reader for expected.json ------------------------------------------------
struct Json {
  std::variant<std::nullptr_t, double, std::string, std::vector<Json>, std::map<std::string, Json>> v;
  bool isNull() const { return std::holds_alternative<std::nullptr_t>(v); }
  double num() const { return std::get<double>(v); }
  const std::string& str() const { return std::get<std::string>(v); }
  const std::vector<Json>& arr() const { return std::get<std::vector<Json>>(v); }
  const Json& operator[](const std::string& k) const { return std::get<std::map<std::string, Json>>(v).at(k); }
  const Json& operator[](std::size_t i) const { return arr().at(i); }
  std::size_t size() const { return arr().size(); }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parse() {
    Json j = value();
    ws();
    if (i_ != s_.size()) throw std::runtime_error("json: trailing content");
    return j;
  }

 private:
  const std::string& s_;
  std::size_t i_ = 0;
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  Json value() {
    ws();
    if (i_ >= s_.size()) throw std::runtime_error("json: unexpected end");
    const char c = s_[i_];
    Json j;
    if (c == '{') {
      ++i_;
      std::map<std::string, Json> m;
      ws();
      if (s_[i_] == '}') {
        ++i_;
        j.v = m;
        return j;
      }
      while (true) {
        ws();
        std::string k = string();
        ws();
        ++i_;  // ':'
        m[k] = value();
        ws();
        if (s_[i_++] == '}') break;
      }
      j.v = std::move(m);
    } else if (c == '[') {
      ++i_;
      std::vector<Json> a;
      ws();
      if (s_[i_] == ']') {
        ++i_;
        j.v = a;
        return j;
      }
      while (true) {
        a.push_back(value());
        ws();
        if (s_[i_++] == ']') break;
      }
      j.v = std::move(a);
    } else if (c == '"') {
      j.v = string();
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
      j.v = nullptr;
    } else if (s_.compare(i_, 3, "NaN") == 0) {
      throw std::runtime_error("json: NaN in expected values");
    } else {
      std::size_t used = 0;
      j.v = std::stod(s_.substr(i_, 40), &used);
      i_ += used;
    }
    return j;
  }
  std::string string() {
    std::string out;
    ++i_;  // opening quote
    while (s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      out.push_back(s_[i_++]);
    }
    ++i_;
    return out;
  }
};

inline Json readJson(const std::string& path) {
  const std::string text = readBytes(path);
  return JsonParser(text).parse();
}

}  // namespace rea_io_test
