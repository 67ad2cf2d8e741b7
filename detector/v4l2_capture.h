// Frames from a V4L2 camera (detector/v4l2_capture.h).
//
// The capture path of the design card: a real camera's raw Bayer or mono
// frames arrive as the same detector::Frame a simulation writes, so every
// calibration runs on them unchanged (docs/capture.md).
//
// The V4L2 streaming-I/O sequence (kernel "Video for Linux API", sections
// "Streaming I/O (Memory Mapping)" and "ioctls"): open the node,
// VIDIOC_QUERYCAP (must be a single-planar video capture device with
// streaming), VIDIOC_ENUM_FMT / VIDIOC_ENUM_FRAMESIZES, VIDIOC_S_FMT then
// VIDIOC_G_FMT (the driver may adjust: the size and FOURCC it returns must be
// the ones asked for), controls (VIDIOC_QUERYCTRL, VIDIOC_S_CTRL /
// VIDIOC_G_CTRL): exposure through V4L2_CID_EXPOSURE_ABSOLUTE (units of
// 100 µs, with V4L2_CID_EXPOSURE_AUTO set to manual) or, in driver units,
// V4L2_CID_EXPOSURE; gain through V4L2_CID_GAIN or V4L2_CID_ANALOGUE_GAIN;
// VIDIOC_REQBUFS + VIDIOC_QUERYBUF + mmap, VIDIOC_QBUF every buffer,
// VIDIOC_STREAMON, then per frame poll() with a timeout, VIDIOC_DQBUF,
// unpack (detector/pixel_format.h), VIDIOC_QBUF; VIDIOC_STREAMOFF, munmap,
// close.
//
// All kernel access goes through the V4l2Device seam (open/ioctl/mmap/
// munmap/poll/close with errno semantics), so a test double can stand in for
// the kernel (tests/detector/v4l2_capture_test.cc); KernelV4l2Device() is the
// real one.
//
// Metadata of each frame (FrameMetadata):
//   source          "v4l2:<device path>"
//   camera_model    VIDIOC_QUERYCAP card name
//   frame_index     the capture's frame counter (0, 1, ...)
//   timestamp_utc   the buffer's timestamp (CLOCK_MONOTONIC on current
//                   drivers) moved to UTC by the realtime-monotonic offset at
//                   stream start, ISO 8601 with µs
//   exposure_s      read back from V4L2_CID_EXPOSURE_ABSOLUTE; else the
//                   request's exposure_s_meta (0 = unknown)
//   adc_bits        the format's depth (override for 16-bit containers)
//   bayer           the FOURCC's phase (origin 0: the delivered image's own
//                   grid; see pixel_format.h)
//   temperature_c   a device control named "... temperature ..." (not the
//                   white-balance colour temperature), read per frame, else
//                   the request's temperature_c_meta
//   gain_dn_per_e, black_level_dn, pitch: from the request (the camera does
//                   not know its EMVA 1288 gain; measure it with `starsim ptc`)
//   extra           v4l2_driver, v4l2_card, v4l2_bus, v4l2_format (name),
//                   v4l2_fourcc, v4l2_sequence, v4l2_timestamp_s (monotonic),
//                   v4l2_exposure (raw control value and its id), v4l2_gain,
//                   v4l2_temperature (raw), every one as text
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detector/frame.h"
#include "detector/pixel_format.h"

namespace starsim::detector {

// The file-descriptor seam: each call has the semantics of the POSIX call of
// the same name (failure: -1 / MAP_FAILED with errno set).
class V4l2Device {
 public:
  virtual ~V4l2Device() = default;
  virtual int Open(const std::string& path, int flags) = 0;
  virtual int Ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* Mmap(size_t length, int prot, int flags, int fd, off_t offset) = 0;
  virtual int Munmap(void* address, size_t length) = 0;
  virtual int Poll(struct pollfd* fds, nfds_t count, int timeout_ms) = 0;
  virtual int Close(int fd) = 0;
  // Device nodes for --list (/dev/video* on the kernel).
  virtual std::vector<std::string> DevicePaths() = 0;
};

// The kernel itself (open(2), ioctl(2), ...).
V4l2Device& KernelV4l2Device();

struct V4l2Control {
  uint32_t id = 0;
  std::string name;
  int type = 0;  // enum v4l2_ctrl_type
  int64_t minimum = 0, maximum = 0, step = 0, default_value = 0;
  std::optional<int64_t> value;  // read with VIDIOC_G_CTRL when readable
  bool read_only = false, inactive = false;
};

struct V4l2FormatInfo {
  uint32_t fourcc = 0;
  std::string description;
  bool supported = false;                      // in SupportedPixelFormats()
  std::vector<std::string> sizes;             // "2592x1944", or "64x64..2592x1944 step 2x2"
};

struct V4l2DeviceInfo {
  std::string path, driver, card, bus_info;
  uint32_t capabilities = 0;  // device_caps
  std::vector<V4l2FormatInfo> formats;
  std::vector<V4l2Control> controls;
};

// Opens path, checks it is a capture device and lists its formats, frame
// sizes and controls. Throws InputError naming path (see V4l2Capture).
V4l2DeviceInfo QueryV4l2Device(V4l2Device& device, const std::string& path);
std::string DescribeV4l2Device(const V4l2DeviceInfo& info);  // the text `starsim capture --list` prints

struct CaptureRequest {
  std::string device_path = "/dev/video0";
  std::string format;          // name or FOURCC; empty: the device's current format, if supported
  int width_px = 0, height_px = 0;  // 0: the device's current size
  std::optional<double> exposure_us;  // V4L2_CID_EXPOSURE_ABSOLUTE (100 µs units)
  std::optional<int64_t> exposure_raw;  // V4L2_CID_EXPOSURE, driver units
  std::optional<int64_t> gain;          // V4L2_CID_GAIN, else V4L2_CID_ANALOGUE_GAIN
  int buffers = 4;             // VIDIOC_REQBUFS count
  int timeout_ms = 5000;       // per dequeue
  int adc_bits = 0;            // 0: the format's depth
  FrameMetadata meta;          // gain_dn_per_e, black_level_dn, pitch, temperature_c, exposure_s defaults
};

// Per-frame record for the capture's metadata table.
struct CaptureRecord {
  int64_t index = 0;
  uint32_t sequence = 0;       // the driver's frame sequence number
  double timestamp_s = 0;      // buffer timestamp (monotonic clock)
  std::string timestamp_utc;
  uint32_t bytes_used = 0;
  int dropped_before = 0;      // sequence gap to the previous frame
};

// One streaming session. The constructor opens and configures the device
// and maps the buffers; Next() returns frames in order; the destructor stops
// streaming and releases everything. Every failure throws InputError with
// file = the device path and key = the ioctl or control:
//   no such device (ENOENT), busy (EBUSY on open, S_FMT or REQBUFS), not a
//   V4L2 device (QUERYCAP fails), not a capture device (no
//   V4L2_CAP_VIDEO_CAPTURE or no V4L2_CAP_STREAMING), unsupported format
//   (lists what the device offers that starsim reads), size or format not
//   taken by the driver, a control the device lacks (lists the ones it has),
//   a control value out of its range, dequeue timeout, a buffer flagged
//   V4L2_BUF_FLAG_ERROR (corrupt) or with fewer bytes than the format needs
//   (short), and any other failed ioctl with strerror.
class V4l2Capture {
 public:
  V4l2Capture(V4l2Device& device, CaptureRequest request);
  ~V4l2Capture();
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  const PixelFormat& format() const { return format_; }
  int width() const { return width_; }
  int height() const { return height_; }
  size_t bytes_per_line() const { return bytes_per_line_; }
  const V4l2DeviceInfo& info() const { return info_; }

  Frame Next(CaptureRecord* record = nullptr);

 private:
  struct Buffer {
    void* address = nullptr;
    size_t length = 0;
  };
  void Configure();
  void ApplyControls();
  std::optional<int64_t> ReadControl(uint32_t id);
  void MapBuffers();
  void Stop() noexcept;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem, int err) const;

  V4l2Device& dev_;
  CaptureRequest req_;
  V4l2DeviceInfo info_;
  int fd_ = -1;
  PixelFormat format_;
  int width_ = 0, height_ = 0;
  size_t bytes_per_line_ = 0, size_image_ = 0;
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  int64_t frames_ = 0;
  std::optional<uint32_t> last_sequence_;
  double realtime_minus_monotonic_s_ = 0;
  std::optional<uint32_t> exposure_id_, gain_id_, temperature_id_;
};

// Writing a capture (or an import) to a folder with no partial output:
// frames go one by one (streaming, one in memory) into a hidden staging
// folder <out_dir>/.<prefix>partial-<pid> and are moved into out_dir, with
// the metadata table <prefix>frames.csv, only once every frame has arrived;
// a failure removes the staging folder, so a failed run leaves no frame.
struct FrameFolderOptions {
  std::string prefix = "capture_";  // frame files <prefix><index, digits wide>.fits
  int digits = 6;
  int64_t first_index = 0;
};

class FrameFolderWriter {
 public:
  FrameFolderWriter(const std::string& out_dir, FrameFolderOptions options, std::string csv_header);
  ~FrameFolderWriter();  // removes the staging folder unless committed
  FrameFolderWriter(const FrameFolderWriter&) = delete;
  FrameFolderWriter& operator=(const FrameFolderWriter&) = delete;
  // Writes frame k (0, 1, ...) of this run; csv_row is the table row after "file,".
  std::string Add(const Frame& frame, const std::string& csv_row);
  void Commit();
  int64_t frames() const { return static_cast<int64_t>(names_.size()); }

 private:
  std::string out_dir_, staging_;
  FrameFolderOptions options_;
  std::string csv_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

// Captures `frames` frames into out_dir (file names and table above);
// progress(done, total) after each. Returns the number written.
int64_t CaptureToFolder(V4l2Device& device, const CaptureRequest& request, int64_t frames, const std::string& out_dir,
                        const FrameFolderOptions& options, const std::function<void(int64_t, int64_t)>& progress = {});

// Recorded raw buffers to frames: raw_file holds whole frames back to back
// (as `v4l2-ctl --stream-mmap --stream-to=FILE` writes them), each
// frame_bytes long (0: bytes_per_line * height; bytes_per_line 0: the
// packed row length). Each is unpacked as `format`, given `meta` (source
// "raw:<file>", frame_index, the format's Bayer phase and depth unless
// meta_adc_bits > 0) and written as above. Throws InputError naming the
// file for a missing or empty file, a size that is not a whole number of
// frames ("truncated"), or a frame that does not unpack (short/corrupt).
int64_t ImportRawFrames(const std::string& raw_file, const PixelFormat& format, int width_px, int height_px,
                        size_t bytes_per_line, size_t frame_bytes, const FrameMetadata& meta, int meta_adc_bits,
                        const std::string& out_dir, const FrameFolderOptions& options,
                        const std::function<void(int64_t, int64_t)>& progress = {});

}  // namespace starsim::detector
