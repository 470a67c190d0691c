// One declaration of a method's options: each option's key, what it accepts, its default, one
// line of doc and how it is read into the method's options struct. From that one list come the
// parse (through core::OptionsReader), the defaults YAML, the `maxinfo list` text and the
// markdown tables of docs/ (`maxinfo list ... --markdown`).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::core {

/// What one option is: the row it gets in the defaults, the help text and the docs.
struct OptionDoc {
  std::string key{};           // within its block; dotted for a nested map ("alpha.initial")
  std::string accepts{};       // the values it takes, as refusals word them ("a number > 0")
  std::string default_yaml{};  // its default, as YAML text ("[256, 256]", "auto")
  std::string doc{};           // one line: what it does
};

/// How defaults_of writes a nested map: on one line (`alpha: {initial: 1.0, tune: true}`, an
/// agent's option groups) or a block of its own lines (a config's sections, `env:`).
enum class NestedStyle { flow, block };

/// The defaults of docs as one map, in declaration order: a dotted key goes into a nested map
/// written in `nested` style; the first of two equal keys keeps its default.
YAML::Node defaults_of(const std::vector<OptionDoc>& docs, NestedStyle nested = NestedStyle::flow);

/// docs followed by those of more whose keys docs lacks (the shared options declared once).
std::vector<OptionDoc> join_options(std::vector<OptionDoc> docs,
                                    const std::vector<OptionDoc>& more);

/// The top-level keys of docs ("alpha" for "alpha.initial"), each once, in order.
std::vector<std::string> top_level_keys(const std::vector<OptionDoc>& docs);

/// The checks of a registry entry with options that core::Registry does not know: a parse, and
/// options that make one map of defaults (Error "registering A KIND: 'NAME' ..." otherwise); the
/// entry's info.keys are set from its options. Entry has info.name, info.keys, options, parse.
template <class Entry>
Entry checked_entry(Entry entry, const std::string& kind) {
  const std::string what =
      "registering " + indefinite_article(kind) + " " + kind + ": '" + entry.info.name + "'";
  if (!entry.parse) fail(what + " has no parse");
  try {
    defaults_of(entry.options);
  } catch (const Error& e) {
    fail(what + ": " + e.what());
  }
  entry.info.keys = top_level_keys(entry.options);
  return entry;
}

/// What OptionsReader::integer accepts for [lo, hi], in its words ("a positive integer", ...).
std::string integer_range_text(std::int64_t lo, std::int64_t hi);

/// A markdown table cell: '|' escaped, newlines as spaces.
std::string markdown_cell(const std::string& text);

/// The reader of the map that holds a dotted key's last part ("alpha.initial": block["alpha"],
/// named where.alpha) and that last part.
std::pair<OptionsReader, std::string> reader_for(const YAML::Node& block, const std::string& where,
                                                 const std::string& key);

/// The options of one method, declared once. T is its options struct; each option reads into it.
template <class T>
class OptionSchema {
 public:
  /// Reads one option: `r` is the reader of the map that holds it, `key` its last part.
  using Read = std::function<void(const OptionsReader& r, const std::string& key, T& out)>;

  /// Any option: its doc row and its read (for keywords, conditional reads, cross-checks).
  OptionSchema& option(OptionDoc doc, Read read) {
    rows_.push_back({std::move(doc), std::move(read)});
    return *this;
  }

  /// A finite number satisfying ok, refused as "expected ACCEPTS".
  template <class M>
  OptionSchema& number(const std::string& key, M T::*member, const std::string& default_yaml,
                       const std::string& doc, const std::string& accepts,
                       std::function<bool(double)> ok) {
    return option({key, accepts, default_yaml, doc},
                  [member, accepts, ok](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = static_cast<M>(r.number(k, ok, accepts));
                  });
  }

  /// A finite number > 0.
  template <class M>
  OptionSchema& positive(const std::string& key, M T::*member, const std::string& default_yaml,
                         const std::string& doc) {
    return number(key, member, default_yaml, doc, "a number > 0", [](double x) { return x > 0; });
  }

  /// A plain decimal integer in [lo, hi] (2.5, 0x10 and 1e3 are refused).
  template <class M>
  OptionSchema& integer(const std::string& key, M T::*member, const std::string& default_yaml,
                        const std::string& doc, std::int64_t lo,
                        std::int64_t hi = std::numeric_limits<std::int64_t>::max()) {
    return option({key, integer_range_text(lo, hi), default_yaml, doc},
                  [member, lo, hi](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = static_cast<M>(r.integer(k, lo, hi));
                  });
  }

  /// A plain decimal integer in [0, 2^64 - 1]: a seed.
  OptionSchema& seed(const std::string& key, std::uint64_t T::*member,
                     const std::string& default_yaml, const std::string& doc) {
    return option({key, "an integer in [0, 2^64 - 1]", default_yaml, doc},
                  [member](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = r.unsigned_integer(k);
                  });
  }

  /// Any scalar, as text (a name, a path); what it accepts is said by `accepts`.
  OptionSchema& text(const std::string& key, std::string T::*member,
                     const std::string& default_yaml, const std::string& doc,
                     const std::string& accepts = "a string") {
    return option({key, accepts, default_yaml, doc},
                  [member](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = r.text(k);
                  });
  }

  /// true or false.
  OptionSchema& flag(const std::string& key, bool T::*member, const std::string& default_yaml,
                     const std::string& doc) {
    return option({key, "true or false", default_yaml, doc},
                  [member](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = r.flag(k);
                  });
  }

  /// A non-empty list of positive integers (layer widths), refused as "expected ACCEPTS".
  template <class M>
  OptionSchema& positive_integers(const std::string& key, std::vector<M> T::*member,
                                  const std::string& default_yaml, const std::string& doc,
                                  const std::string& accepts) {
    return option({key, accepts, default_yaml, doc},
                  [member, accepts](const OptionsReader& r, const std::string& k, T& out) {
                    const std::vector<std::int64_t> v = r.positive_integers(k, accepts);
                    out.*member = std::vector<M>(v.begin(), v.end());
                  });
  }

  /// A schedule (`maxinfo list schedules`).
  OptionSchema& schedule(const std::string& key, std::shared_ptr<const Schedule> T::*member,
                         const std::string& default_yaml, const std::string& doc) {
    return option({key, "a schedule", default_yaml, doc},
                  [member](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = r.schedule(k);
                  });
  }

  /// A schedule of probabilities (values in [0, 1]).
  OptionSchema& probability_schedule(const std::string& key,
                                     std::shared_ptr<const Schedule> T::*member,
                                     const std::string& default_yaml, const std::string& doc) {
    return option({key, "a schedule of values in [0, 1]", default_yaml, doc},
                  [member](const OptionsReader& r, const std::string& k, T& out) {
                    out.*member = r.probability_schedule(k);
                  });
  }

  /// Every option of part, read into out.*member: options shared by several methods (SAC's,
  /// the ensemble's) declared once in their own file.
  template <class U>
  OptionSchema& include(const OptionSchema<U>& part, U T::*member) {
    for (const auto& row : part.rows())
      option(row.doc, [member, read = row.read](const OptionsReader& r, const std::string& k,
                                                T& out) { read(r, k, out.*member); });
    return *this;
  }

  /// Reads every option of block (its dotted name `where`, e.g. "agent") into a copy of start,
  /// in declaration order; the first bad value throws UsageError naming its full key.
  T parse(const YAML::Node& block, const std::string& where, T start = {}) const {
    for (const Row& row : rows_) {
      const auto [reader, last] = reader_for(block, where, row.doc.key);
      row.read(reader, last, start);
    }
    return start;
  }

  /// The options' doc rows, in declaration order.
  std::vector<OptionDoc> docs() const {
    std::vector<OptionDoc> out;
    for (const Row& row : rows_) out.push_back(row.doc);
    return out;
  }

  /// The options' defaults as one map (defaults_of).
  YAML::Node defaults(NestedStyle nested = NestedStyle::flow) const {
    return defaults_of(docs(), nested);
  }

  /// A declared option: its doc row and its read.
  struct Row {
    OptionDoc doc;
    Read read;
  };
  /// The declared options, in order.
  const std::vector<Row>& rows() const { return rows_; }

 private:
  std::vector<Row> rows_;
};

}  // namespace maxinfo::core
