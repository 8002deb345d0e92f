#pragma once
// A copy of a plant's mutable data (state, time, actuator and sensor states, noise generators),
// made for one plant model: Plant::make_snapshot builds one at setup time, save_snapshot and
// restore_snapshot copy into and out of it on the loop thread without allocating.
#include <memory>
#include <utility>

namespace hil::plant {

class PlantSnapshot {
 public:
  virtual ~PlantSnapshot() = default;
  PlantSnapshot(const PlantSnapshot&) = delete;
  PlantSnapshot& operator=(const PlantSnapshot&) = delete;

  // The model the snapshot belongs to: plants refuse a snapshot of another model. The snapshot
  // keeps it alive, so the address cannot be reused by another model while the snapshot exists.
  const void* model() const noexcept { return model_.get(); }

 protected:
  explicit PlantSnapshot(std::shared_ptr<const void> model) noexcept : model_(std::move(model)) {}

 private:
  std::shared_ptr<const void> model_;
};

// The snapshot of a plant whose mutable part is Data (a plain, fixed-size struct).
template <class Data>
class PlantDataSnapshot final : public PlantSnapshot {
 public:
  PlantDataSnapshot(std::shared_ptr<const void> model, const Data& initial)
      : PlantSnapshot(std::move(model)), data(initial) {}
  Data data;
};

// For the plants' save_snapshot / restore_snapshot: the snapshot's data if it was made for model
// (model identity implies the plant type, so the downcast is sound), else nullptr.
template <class Data>
Data* snapshot_data(PlantSnapshot& snapshot, const void* model) noexcept {
  if (snapshot.model() != model) return nullptr;
  return &static_cast<PlantDataSnapshot<Data>&>(snapshot).data;
}
template <class Data>
const Data* snapshot_data(const PlantSnapshot& snapshot, const void* model) noexcept {
  if (snapshot.model() != model) return nullptr;
  return &static_cast<const PlantDataSnapshot<Data>&>(snapshot).data;
}

// What the plants' make_snapshot / save_snapshot / restore_snapshot do with their Data.
template <class Data>
std::unique_ptr<PlantSnapshot> make_data_snapshot(std::shared_ptr<const void> model,
                                                  const Data& data) {
  return std::make_unique<PlantDataSnapshot<Data>>(std::move(model), data);
}
template <class Data>
bool save_data_snapshot(PlantSnapshot& snapshot, const void* model, const Data& data) noexcept {
  Data* const out = snapshot_data<Data>(snapshot, model);
  if (out == nullptr) return false;
  *out = data;
  return true;
}
template <class Data>
bool restore_data_snapshot(const PlantSnapshot& snapshot, const void* model, Data& data) noexcept {
  const Data* const in = snapshot_data<Data>(snapshot, model);
  if (in == nullptr) return false;
  data = *in;
  return true;
}

}  // namespace hil::plant
