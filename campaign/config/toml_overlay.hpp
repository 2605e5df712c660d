// Values a campaign sets over a document's own (README "Campaigns": a level's or a phase's
// `set`/`scale` keys), applied where the reader reads that key: each value enters the parameter
// struct through the key's description and rule, as if the file had it, and an error in it is
// said at the campaign file's line and key that set it. The document itself is not copied,
// patched or written out again (the planner reads each of a campaign's thousands of
// combinations over the template and the aircraft and ship files as parsed once).
//
//   TomlOverlay o;
//   o.set({{"motion"}, {"heading_deg"}}, node, {"c.toml", 14, "axis[0].values[2]"});
//   o.scale({{"station", 1}, {"oleo"}, {"gas_volume_m3"}}, 1.1, origin);
//   TomlDocument::view({owner, &template_table}, path, log, overlay_ptr)
//
// An overlay remembers what it made for a read (a scaled value, a patched array, an empty
// table): one per case read, not shared between threads (the run builds one per case).
//
// A path's last part may index an element of an array (`attach_m[0]`, a table of `lashing[1]`).
// Tables a path needs that the document lacks exist, empty, for the reader (as a file that
// spelt them out empty), set only: a scale needs the value it scales. The reader matches keys
// by their dotted text as its errors name them (KeyError::key: `motion."a b"`, `station[1].x_m`).
#pragma once

// toml++ is configured by its CMake target for every source of dicamp_campaign (see
// toml_state.hpp for the checks); callers hand over the campaign file's own nodes.
#include <toml++/toml.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dicamp::campaign {

// Where an overlay value comes from: the campaign file, its line and the key as the user wrote
// it ("axis[1].levels[0].set.\"motion.heading_deg\"").
struct OverlayOrigin {
  std::string file;
  int line = 0;
  std::string display;
};

// A table parsed once and read as a document many times (TomlDocument::view), with what keeps
// it alive.
struct TomlTableRef {
  std::shared_ptr<const void> owner;
  const toml::table* table = nullptr;
};

// One element of a key path: a key, optionally indexed into an array ("station[1]").
struct KeyPart {
  std::string key;
  int index = -1;
};

class TomlOverlay {
 public:
  // `value` is borrowed: it must outlive every read (the campaign file's parsed nodes).
  void set(const std::vector<KeyPart>& path, const toml::node& value, OverlayOrigin origin);
  // The same for a value the overlay keeps itself (the planner's case name and seed).
  void set_owned(const std::vector<KeyPart>& path, std::unique_ptr<toml::node> value,
                 OverlayOrigin origin);
  void scale(const std::vector<KeyPart>& path, double factor, OverlayOrigin origin);

  bool empty() const { return entries_.empty(); }
  // The entries as text, exact (doubles round-trip): equal signatures read equal values, so a
  // cache of files read by text may key on it.
  std::string signature() const;

  // What the reader sees at `dotted` (a key of a table of the document) where the document has
  // `base` (nullptr if absent): an overlay value, a copy of an array with the overlay's elements
  // in it, an empty table some overlay key needs, or `base`. InputError at the overlay's origin
  // where a value cannot be applied (a scale of an absent or non-numeric value, an element of
  // what is not an array, out of its range).
  const toml::node* resolve(const std::string& dotted, const toml::node* base) const;

  // Where the value at `dotted` (element `element` of it, or -1) comes from, for the reader's
  // errors: the overlay value that is it or holds it (a table or array of tables the overlay
  // set: `rest` is the path below the override, ".deck_m" or "[0].deck_m", to name after its
  // key); nullptr where the document's own value is read. `element` is cleared where the
  // overlay set that one element (its origin names it).
  struct Within {
    const OverlayOrigin* origin = nullptr;
    std::string rest;
  };
  Within origin_of(const std::string& dotted, int& element) const;

  // The origin of the first key that needs the table at `dotted` where the document lacks it
  // (the overlay made it, empty), else nullptr: a key missing from it is missing there.
  const OverlayOrigin* created_table(const std::string& dotted) const;

  // The line in the document of an element of an array the overlay copied to change other
  // elements of (toml++ copies no source positions), or 0.
  int document_line(const toml::node& element) const;

  // The keys the overlay gives the table at `prefix` ("" for the root): its whole values there
  // and the tables it needs there, for the strict-key check (the reader's, against the keys it
  // asked about).
  struct Added {
    std::string key;              // as in the table, unquoted
    const OverlayOrigin* origin;  // the value's, or the first key's that needs the table
    int line;
  };
  std::vector<Added> added_under(const std::string& prefix) const;

 private:
  struct Entry {
    std::string parent, leaf;           // the table's dotted key ("" at the root) and the key in it
    const toml::node* value = nullptr;  // set
    std::optional<double> factor;       // scale
    std::map<int, std::pair<const toml::node*, OverlayOrigin>> elements;  // set, element by element
    OverlayOrigin origin;
    mutable std::unique_ptr<toml::node> made;  // a scaled value or a patched array, once read
  };
  // A table a key needs: where it sits, the first origin that needs it, and the empty table the
  // reader got where the document lacks it (then the overlay made it).
  struct Table {
    std::string parent, leaf;
    OverlayOrigin origin;
    mutable std::optional<toml::table> made;
  };
  // The entry of the path's key (its last part's index cut off into `element`), with the tables
  // before it recorded as needed.
  Entry& entry(const std::vector<KeyPart>& path, const OverlayOrigin& origin, int& element);

  std::map<std::string, Entry, std::less<>> entries_;  // by dotted key (no element)
  std::map<std::string, Table, std::less<>> tables_;   // by dotted key
  std::vector<std::unique_ptr<toml::node>> owned_;
  mutable std::map<const toml::node*, int> copied_lines_;
};

}  // namespace dicamp::campaign
