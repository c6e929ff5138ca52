#pragma once
// HDF5 handles closed by their own close function and the error reporting of the kinematics
// file; private to libcore and included only by kinematics_file.cc, the one translation unit
// that uses HDF5 (STYLE.md §3).

#include <hdf5.h>

#include <string>
#include <utility>

namespace manikin::hdf5 {

// An HDF5 identifier closed by its own close function.
class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hid() { Reset(); }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  void Reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

inline Hid File(hid_t id) { return Hid(id, H5Fclose); }
inline Hid Group(hid_t id) { return Hid(id, H5Gclose); }
inline Hid Dataset(hid_t id) { return Hid(id, H5Dclose); }
inline Hid Space(hid_t id) { return Hid(id, H5Sclose); }
inline Hid Type(hid_t id) { return Hid(id, H5Tclose); }
inline Hid Attr(hid_t id) { return Hid(id, H5Aclose); }
inline Hid Plist(hid_t id) { return Hid(id, H5Pclose); }

// File access without HDF5's file lock, for the writer and the reader alike (HDF5 refuses to
// open a file twice with different locking): a reader, ours or h5py, can then open a file
// that a running solver is still writing and sees the frames up to the writer's last flush.
inline Hid FileAccess() {
  Hid fapl = Plist(H5Pcreate(H5P_FILE_ACCESS));
#if H5_VERSION_GE(1, 12, 1) || (H5_VERS_MAJOR == 1 && H5_VERS_MINOR == 10 && H5_VERS_RELEASE >= 7)
  H5Pset_file_locking(fapl.get(), false, true);
#endif
  return fapl;
}

// HDF5 prints its error stack to stderr by default; we report our own messages.
inline void SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

inline herr_t FirstErrorCallback(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

// The most specific message on HDF5's error stack (then cleared), as ": message" or "".
inline std::string Hdf5Detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, FirstErrorCallback, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail.empty() ? "" : " (HDF5: " + detail + ")";
}

// Thrown inside the writer and reader when an HDF5 call fails or the content is wrong;
// caught at their public entry points and turned into a message.
struct Failure {
  std::string message;
};

[[noreturn]] inline void Fail(std::string message) { throw Failure{std::move(message)}; }

inline hid_t Check(hid_t id, const std::string& what) {
  if (id < 0) Fail(what + Hdf5Detail());
  return id;
}
inline void Check(herr_t status, const char* what, const std::string& name) {
  if (status < 0) Fail(std::string(what) + " " + name + Hdf5Detail());
}

}  // namespace manikin::hdf5
