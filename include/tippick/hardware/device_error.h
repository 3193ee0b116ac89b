#pragma once
/// The typed error of a device (a serial port, the motor controllers behind it).

#include <stdexcept>
#include <string>

namespace tippick {

/// What went wrong with a device; the CLI maps it to an exit code (docs/spec/cli.md).
enum class DeviceErrorKind {
  kNotResponding,  ///< the device is silent or its replies do not get through (exit 69)
  kIo,             ///< the device cannot be opened, read or written, or it closed (exit 74)
};

/// A device failure. what() is one line naming the device: "DEVICE: what happened".
class DeviceError : public std::runtime_error {
 public:
  DeviceError(DeviceErrorKind kind, const std::string& device, const std::string& what)
      : std::runtime_error(device + ": " + what), kind_(kind), device_(device) {}
  DeviceErrorKind kind() const { return kind_; }
  const std::string& device() const { return device_; }

 private:
  DeviceErrorKind kind_;
  std::string device_;
};

}  // namespace tippick
