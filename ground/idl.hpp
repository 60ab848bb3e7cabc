#pragma once
// A reader of the OMG IDL that message schemas are written in (modules, structs,
// enums, typedefs, constants, sequences, arrays, strings, the primitive types), and
// a decoder of CDR (XCDR1, either byte order) into JSON driven by it. Enough for
// the IDL of ROS 2 messages and of alight's own; not a full IDL 4 compiler.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace alight::ground {

enum class Prim { kBool, kChar, kOctet, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat,
                  kDouble, kString, kStruct, kEnum, kSequence };

struct IdlType {
  Prim kind = Prim::kInt32;
  std::string name;                      // kStruct, kEnum: the fully qualified name
  std::shared_ptr<IdlType> element;      // kSequence
  std::vector<size_t> dims;              // a fixed-size array of this type, outermost first
  size_t bound = 0;                      // kSequence, kString: the most elements (characters); 0: no bound
};

struct IdlMember {
  std::string name;
  IdlType type;
};

/// `const TYPE NAME = VALUE;` in a module. ROS 2 puts the constants of a message
/// `pkg::msg::T` into the module `pkg::msg::T_Constants`.
struct IdlConstant {
  IdlType type;
  std::string name;
  std::string value;  // as written; a string literal without its quotes
};

struct IdlStruct {
  std::string name;  // "pkg::msg::T"
  std::vector<IdlMember> members;
};

/// Every type of one or more IDL texts.
class IdlSchema {
 public:
  /// Parses `text` and adds its types. Returns the problem ("line 3: expected ';'"), or nothing.
  std::optional<std::string> parse(const std::string& text);
  const IdlStruct* find(const std::string& name) const;
  /// The constants declared in module `module` ("pkg::msg::T_Constants"), in file order.
  const std::vector<IdlConstant>& constants(const std::string& module) const;

  /// Decodes one CDR sample (with its 4-byte encapsulation header) of struct `root`.
  /// Octet sequences longer than `max_bytes` become a string "<N bytes>". Throws
  /// std::runtime_error on data that does not fit the type.
  nlohmann::ordered_json decode(const std::string& root, const unsigned char* data, size_t size,
                                size_t max_bytes = 64) const;

  /// The stamp [ns since the epoch of its clock] of a sample whose struct begins with a
  /// std_msgs::msg::Header (or builtin_interfaces::msg::Time), if it does.
  std::optional<int64_t> stamp_ns(const std::string& root, const unsigned char* data, size_t size) const;

 private:
  friend class IdlParser;
  friend class CdrDecoder;
  std::map<std::string, IdlStruct> structs_;
  std::map<std::string, std::vector<std::string>> enums_;
  std::map<std::string, IdlType> typedefs_;
  std::map<std::string, std::vector<IdlConstant>> constants_;  // by module
};

}  // namespace alight::ground
