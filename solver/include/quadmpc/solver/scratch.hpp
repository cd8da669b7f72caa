#pragma once
// Work space that a knot needs only while one of its calc/calcDiff calls runs: a rigid-body
// algorithm's intermediate quantities, the full-size Jacobians an integrator reads a block of.
// Knots evaluated one after another on one thread can share it instead of each keeping a copy:
// with a hundred knots the copies (about 100 kB a multibody knot) did not fit the caches, and
// every knot evaluation went to memory for them.
//
// Entries are keyed by an address the model chooses (a multibody model uses its dynamics::Model,
// so every knot of one robot shares one dynamics::Data) and created at set-up by reserve();
// get() during a call does not allocate. A ShootingProblem keeps one Scratch per thread and lends
// it to each knot it evaluates; data created on its own owns one (ActionDataAbstract).
// Nothing in a Scratch survives from one call to the next as far as results are concerned:
// whatever a call reads, it wrote in the same call.
#include <memory>
#include <stdexcept>
#include <typeinfo>
#include <vector>

namespace quadmpc::solver {

class Scratch {
 public:
  // The entry for key, created by make() (returning std::shared_ptr<T>) when absent. Allocates
  // when it creates: set-up only.
  template <typename T, typename Make>
  T& reserve(const void* key, Make&& make) {
    if (T* existing = find<T>(key)) return *existing;
    std::shared_ptr<T> object = make();
    T& ref = *object;
    entries_.push_back(Entry{key, &typeid(T), std::move(object)});
    return ref;
  }

  // The entry reserved for key. No allocation; a missing entry is a set-up bug (the model did
  // not reserve what it uses) and throws std::logic_error.
  template <typename T>
  T& get(const void* key) const {
    if (T* existing = find<T>(key)) return *existing;
    throw std::logic_error("Scratch: no entry reserved for this model");
  }

  bool empty() const { return entries_.empty(); }

 private:
  struct Entry {
    const void* key;
    const std::type_info* type;
    std::shared_ptr<void> object;
  };

  template <typename T>
  T* find(const void* key) const {
    for (const Entry& e : entries_) {
      if (e.key == key && *e.type == typeid(T)) return static_cast<T*>(e.object.get());
    }
    return nullptr;
  }

  std::vector<Entry> entries_;
};

// Which Scratch a data's calls use: one of its own, reserved at creation, until a ShootingProblem
// lends it one of its per-thread ones (which frees the own one). Lent scratch belongs to the
// problem: such data must not be evaluated after the problem is gone.
struct ScratchBinding {
  Scratch* scratch = nullptr;
  std::unique_ptr<Scratch> owned_scratch;

  // Reserves what `model` needs (model.reserveScratch) in a Scratch of the data's own; none
  // when it needs nothing.
  template <typename Model>
  void ownScratchFor(const Model& model) {
    auto own = std::make_unique<Scratch>();
    model.reserveScratch(*own);
    if (!own->empty()) {
      owned_scratch = std::move(own);
      scratch = owned_scratch.get();
    }
  }
  void lendScratch(Scratch& lent) {
    scratch = &lent;
    owned_scratch.reset();
  }
};

}  // namespace quadmpc::solver
