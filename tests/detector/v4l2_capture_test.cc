// The V4L2 capture loop (detector/v4l2_capture.h) against a TEST DOUBLE.
//
// *** FakeV4l2Device below is a test double at the file-descriptor seam, not
// *** the kernel and not a virtual V4L2 device (vivid / v4l2loopback cannot
// *** be loaded on the CI machine). It implements the ioctls the capture
// *** path uses with the kernel's structures and errno conventions, delivers
// *** scripted frames packed by detector/pixel_format.h, and can inject each
// *** failure. A real camera is checked by the manual procedure of
// *** docs/capture.md.
#include "detector/v4l2_capture.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "detector/fits_io.h"

namespace starsim::detector {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct FakeControl {
  v4l2_queryctrl q{};
  int32_t value = 0;
};

// TEST DOUBLE of a V4L2 camera node (see the file comment).
class FakeV4l2Device final : public V4l2Device {
 public:
  // Configuration.
  std::string path = "/dev/video7";
  int open_errno = 0;               // e.g. EBUSY
  bool is_v4l2 = true;              // false: QUERYCAP fails with ENOTTY (a tty, /dev/null)
  uint32_t caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<uint32_t> fourccs = {MakeFourcc('Y', 'U', 'Y', 'V'), MakeFourcc('p', 'g', 'C', 'C'), MakeFourcc('B', 'A', '1', '2')};
  std::vector<std::pair<uint32_t, uint32_t>> sizes = {{64, 48}, {32, 16}};
  size_t padding = 4;               // bytesperline = packed row + padding
  int sfmt_errno = 0, reqbufs_errno = 0;
  int stall_after = 1 << 30;        // frames delivered before poll() times out
  std::set<int> error_frames, short_frames;
  std::set<int> skip_sequence_before;  // frames preceded by a dropped sequence number
  std::map<uint32_t, FakeControl> controls;

  v4l2_pix_format fmt_{};  // the device's current format

  // Observed.
  std::vector<std::string> calls;
  int open_fds = 0, mapped = 0;
  bool streaming = false;

  FakeV4l2Device() {
    fmt_.width = 64;
    fmt_.height = 48;
    fmt_.pixelformat = MakeFourcc('p', 'g', 'C', 'C');
    fmt_.bytesperline = 100;
    fmt_.sizeimage = 4800;
    AddControl(V4L2_CID_EXPOSURE_AUTO, "Auto Exposure", V4L2_CTRL_TYPE_MENU, 0, 3, 3);
    AddControl(V4L2_CID_EXPOSURE_ABSOLUTE, "Exposure Time, Absolute", V4L2_CTRL_TYPE_INTEGER, 1, 10000, 100);
    AddControl(V4L2_CID_GAIN, "Gain", V4L2_CTRL_TYPE_INTEGER, 0, 64, 1);
    AddControl(V4L2_CID_WHITE_BALANCE_TEMPERATURE, "White Balance Temperature", V4L2_CTRL_TYPE_INTEGER, 2800, 6500, 4600);
    AddControl(V4L2_CID_PRIVATE_BASE + 1, "Sensor Temperature", V4L2_CTRL_TYPE_INTEGER, -40, 125, 41, V4L2_CTRL_FLAG_READ_ONLY);
  }
  void AddControl(uint32_t id, const char* name, v4l2_ctrl_type type, int32_t lo, int32_t hi, int32_t value, uint32_t flags = 0) {
    FakeControl c;
    c.q.id = id;
    c.q.type = type;
    std::strncpy(reinterpret_cast<char*>(c.q.name), name, sizeof c.q.name - 1);
    c.q.minimum = lo;
    c.q.maximum = hi;
    c.q.step = 1;
    c.q.default_value = value;
    c.q.flags = flags;
    c.value = value;
    controls[id] = c;
  }

  // The frame the fake camera sees at index k (packed into the current format).
  Image<uint16_t> Scene(int k) const {
    Image<uint16_t> img(static_cast<int>(fmt_.width), static_cast<int>(fmt_.height));
    const uint32_t max = (1u << FindPixelFormat(fmt_.pixelformat)->bits) - 1u;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) img.at(x, y) = static_cast<uint16_t>((static_cast<uint32_t>(x * 37 + y * 101 + k * 1009)) & max);
    }
    return img;
  }

  int Open(const std::string& p, int) override {
    calls.push_back("open");
    if (p != path) return errno = ENOENT, -1;
    if (open_errno) return errno = open_errno, -1;
    ++open_fds;
    return 42;
  }
  int Close(int) override {
    calls.push_back("close");
    --open_fds;
    return 0;
  }
  void* Mmap(size_t length, int, int, int, off_t offset) override {
    const size_t i = static_cast<size_t>(offset) / kStride;
    if (i >= buffers_.size() || length != buffers_[i].size()) return errno = EINVAL, MAP_FAILED;
    ++mapped;
    return buffers_[i].data();
  }
  int Munmap(void*, size_t) override {
    --mapped;
    return 0;
  }
  int Poll(struct pollfd* fds, nfds_t, int) override {
    calls.push_back("poll");
    if (!streaming || delivered_ >= stall_after || queued_.empty()) return 0;  // timeout
    fds[0].revents = POLLIN;
    return 1;
  }
  std::vector<std::string> DevicePaths() override { return {path}; }

  int Ioctl(int, unsigned long request, void* arg) override {
    switch (request) {
      case VIDIOC_QUERYCAP: {
        calls.push_back("QUERYCAP");
        if (!is_v4l2) return errno = ENOTTY, -1;
        auto* c = static_cast<v4l2_capability*>(arg);
        *c = {};
        std::strcpy(reinterpret_cast<char*>(c->driver), "fake");
        std::strcpy(reinterpret_cast<char*>(c->card), "Test double camera");
        std::strcpy(reinterpret_cast<char*>(c->bus_info), "test:0");
        c->capabilities = caps | V4L2_CAP_DEVICE_CAPS;
        c->device_caps = caps;
        return 0;
      }
      case VIDIOC_ENUM_FMT: {
        auto* d = static_cast<v4l2_fmtdesc*>(arg);
        if (d->index >= fourccs.size() || d->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return errno = EINVAL, -1;
        d->pixelformat = fourccs[d->index];
        std::snprintf(reinterpret_cast<char*>(d->description), sizeof d->description, "fake %s", FourccText(d->pixelformat).c_str());
        return 0;
      }
      case VIDIOC_ENUM_FRAMESIZES: {
        auto* s = static_cast<v4l2_frmsizeenum*>(arg);
        if (s->index >= sizes.size()) return errno = EINVAL, -1;
        s->type = V4L2_FRMSIZE_TYPE_DISCRETE;
        s->discrete = {sizes[s->index].first, sizes[s->index].second};
        return 0;
      }
      case VIDIOC_G_FMT:
        calls.push_back("G_FMT");
        static_cast<v4l2_format*>(arg)->fmt.pix = fmt_;
        return 0;
      case VIDIOC_S_FMT: {
        calls.push_back("S_FMT");
        if (sfmt_errno) return errno = sfmt_errno, -1;
        auto& p = static_cast<v4l2_format*>(arg)->fmt.pix;
        // Like a driver: an unknown format falls back to the first, an unknown size to the first size.
        bool known = false;
        for (uint32_t f : fourccs) known = known || f == p.pixelformat;
        if (!known) p.pixelformat = fourccs.front();
        bool size_ok = false;
        for (const auto& [w, h] : sizes) size_ok = size_ok || (w == p.width && h == p.height);
        if (!size_ok) p.width = sizes.front().first, p.height = sizes.front().second;
        const auto f = FindPixelFormat(p.pixelformat);
        p.bytesperline = static_cast<uint32_t>((f ? MinBytesPerLine(*f, static_cast<int>(p.width)) : 2 * p.width) + padding);
        p.sizeimage = p.bytesperline * p.height;
        fmt_ = p;
        return 0;
      }
      case VIDIOC_QUERYCTRL: {
        auto* q = static_cast<v4l2_queryctrl*>(arg);
        if (q->id & V4L2_CTRL_FLAG_NEXT_CTRL) {
          const auto it = controls.upper_bound(q->id & ~(V4L2_CTRL_FLAG_NEXT_CTRL | V4L2_CTRL_FLAG_NEXT_COMPOUND));
          if (it == controls.end()) return errno = EINVAL, -1;
          *q = it->second.q;
          return 0;
        }
        const auto it = controls.find(q->id);
        if (it == controls.end()) return errno = EINVAL, -1;
        *q = it->second.q;
        return 0;
      }
      case VIDIOC_G_CTRL: {
        auto* c = static_cast<v4l2_control*>(arg);
        const auto it = controls.find(c->id);
        if (it == controls.end()) return errno = EINVAL, -1;
        c->value = it->second.value;
        return 0;
      }
      case VIDIOC_S_CTRL: {
        auto* c = static_cast<v4l2_control*>(arg);
        const auto it = controls.find(c->id);
        if (it == controls.end()) return errno = EINVAL, -1;
        if (c->value < it->second.q.minimum || c->value > it->second.q.maximum) return errno = ERANGE, -1;
        calls.push_back("S_CTRL " + std::string(reinterpret_cast<const char*>(it->second.q.name)) + "=" + std::to_string(c->value));
        it->second.value = c->value;
        return 0;
      }
      case VIDIOC_REQBUFS: {
        calls.push_back("REQBUFS");
        if (reqbufs_errno) return errno = reqbufs_errno, -1;
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        if (r->memory != V4L2_MEMORY_MMAP) return errno = EINVAL, -1;
        r->count = std::min<uint32_t>(r->count, 3);  // drivers may grant fewer
        buffers_.assign(r->count, std::vector<uint8_t>(fmt_.sizeimage));
        return 0;
      }
      case VIDIOC_QUERYBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= buffers_.size()) return errno = EINVAL, -1;
        b->length = static_cast<uint32_t>(buffers_[b->index].size());
        b->m.offset = static_cast<uint32_t>(b->index * kStride);
        return 0;
      }
      case VIDIOC_QBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= buffers_.size()) return errno = EINVAL, -1;
        queued_.push_back(b->index);
        return 0;
      }
      case VIDIOC_DQBUF: {
        calls.push_back("DQBUF");
        if (!streaming || queued_.empty() || delivered_ >= stall_after) return errno = EAGAIN, -1;
        auto* b = static_cast<v4l2_buffer*>(arg);
        const uint32_t i = queued_.front();
        queued_.erase(queued_.begin());
        const int k = delivered_++;
        const auto bytes = Pack(Scene(k), *FindPixelFormat(fmt_.pixelformat), fmt_.bytesperline);
        std::copy(bytes.begin(), bytes.end(), buffers_[i].begin());
        if (skip_sequence_before.count(k)) ++sequence_;
        b->index = i;
        b->bytesused = short_frames.count(k) ? fmt_.sizeimage / 2 : fmt_.sizeimage;
        b->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | (error_frames.count(k) ? V4L2_BUF_FLAG_ERROR : 0);
        b->sequence = sequence_++;
        b->timestamp.tv_sec = 1000 + k;
        b->timestamp.tv_usec = 250000;
        return 0;
      }
      case VIDIOC_STREAMON:
        calls.push_back("STREAMON");
        streaming = true;
        return 0;
      case VIDIOC_STREAMOFF:
        calls.push_back("STREAMOFF");
        streaming = false;
        return 0;
      default:
        return errno = ENOTTY, -1;
    }
  }

 private:
  static constexpr size_t kStride = 1 << 24;
  std::vector<std::vector<uint8_t>> buffers_;
  std::vector<uint32_t> queued_;
  int delivered_ = 0;
  uint32_t sequence_ = 0;
};

CaptureRequest Request() {
  CaptureRequest r;
  r.device_path = "/dev/video7";
  r.format = "SGRBG12P";
  r.width_px = 64;
  r.height_px = 48;
  r.timeout_ms = 10;
  r.meta.gain_dn_per_e = 0.5;
  r.meta.black_level_dn = 42;
  return r;
}

std::string CaptureError(FakeV4l2Device& dev, const CaptureRequest& r, int frames = 1) {
  try {
    V4l2Capture c(dev, r);
    for (int k = 0; k < frames; ++k) c.Next();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

size_t Index(const std::vector<std::string>& calls, const std::string& what) {
  return static_cast<size_t>(std::find(calls.begin(), calls.end(), what) - calls.begin());
}

TEST(V4l2CaptureTestDouble, CapturesFramesWithTheirMetadataAndReleasesEverything) {
  FakeV4l2Device dev;
  CaptureRequest r = Request();
  r.exposure_us = 12000;
  r.gain = 8;
  {
    V4l2Capture c(dev, r);
    EXPECT_EQ(c.format().name, "SGRBG12P");
    EXPECT_EQ(c.bytes_per_line(), 96u + 4u);  // 64 px of 12P = 96 bytes, plus the driver's padding
    std::string last_utc;
    for (int k = 0; k < 3; ++k) {
      CaptureRecord rec;
      const Frame f = c.Next(&rec);
      EXPECT_EQ(f.dn.data, dev.Scene(k).data) << "frame " << k;
      EXPECT_EQ(f.meta.frame_index, k);
      EXPECT_EQ(f.meta.source, "v4l2:/dev/video7");
      EXPECT_EQ(f.meta.camera_model, "Test double camera");
      EXPECT_EQ(f.meta.bayer, BayerPattern::kGRBG);
      EXPECT_EQ(f.meta.adc_bits, 12);
      EXPECT_DOUBLE_EQ(f.meta.exposure_s, 0.012);  // 120 x 100 us, read back
      EXPECT_DOUBLE_EQ(f.meta.temperature_c, 41);  // the sensor temperature, not the white balance's 4600 K
      EXPECT_DOUBLE_EQ(f.meta.gain_dn_per_e, 0.5);
      EXPECT_DOUBLE_EQ(f.meta.black_level_dn, 42);
      EXPECT_EQ(f.meta.extra.at("v4l2_gain"), "8");
      EXPECT_EQ(f.meta.extra.at("v4l2_exposure"), "120");
      EXPECT_EQ(f.meta.extra.at("v4l2_format"), "SGRBG12P");
      EXPECT_EQ(f.meta.extra.at("v4l2_bus"), "test:0");
      EXPECT_EQ(f.meta.extra.at("v4l2_sequence"), std::to_string(k));
      EXPECT_DOUBLE_EQ(rec.timestamp_s, 1000.25 + k);
      EXPECT_EQ(f.meta.timestamp_utc.size(), 27u);  // 2026-12-13T10:31:31.250000Z
      EXPECT_EQ(f.meta.timestamp_utc.back(), 'Z');
      EXPECT_GT(f.meta.timestamp_utc, last_utc);
      last_utc = f.meta.timestamp_utc;
    }
  }
  // The V4L2 sequence, in order, and nothing left open or mapped.
  const auto& calls = dev.calls;
  EXPECT_LT(Index(calls, "QUERYCAP"), Index(calls, "S_FMT"));
  EXPECT_LT(Index(calls, "S_CTRL Auto Exposure=1"), Index(calls, "S_CTRL Exposure Time, Absolute=120"));
  EXPECT_LT(Index(calls, "S_CTRL Gain=8"), Index(calls, "REQBUFS"));
  EXPECT_LT(Index(calls, "REQBUFS"), Index(calls, "STREAMON"));
  EXPECT_LT(Index(calls, "STREAMON"), Index(calls, "DQBUF"));
  EXPECT_LT(Index(calls, "DQBUF"), Index(calls, "STREAMOFF"));
  EXPECT_EQ(calls.back(), "close");
  EXPECT_EQ(dev.open_fds, 0);
  EXPECT_EQ(dev.mapped, 0);
  EXPECT_FALSE(dev.streaming);
}

TEST(V4l2CaptureTestDouble, ListsFormatsSizesAndControls) {
  FakeV4l2Device dev;
  const V4l2DeviceInfo info = QueryV4l2Device(dev, "/dev/video7");
  EXPECT_EQ(info.card, "Test double camera");
  ASSERT_EQ(info.formats.size(), 3u);
  EXPECT_FALSE(info.formats[0].supported);  // YUYV
  EXPECT_TRUE(info.formats[1].supported);
  EXPECT_EQ(info.formats[1].sizes, (std::vector<std::string>{"64x48", "32x16"}));
  const std::string text = DescribeV4l2Device(info);
  EXPECT_THAT(text, HasSubstr("pgCC  SGRBG12P"));
  EXPECT_THAT(text, HasSubstr("YUYV  (not read by starsim)"));
  EXPECT_THAT(text, HasSubstr("Exposure Time, Absolute  [1, 10000]"));
  EXPECT_THAT(text, HasSubstr("Sensor Temperature  [-40, 125] step 1 default 41 value 41 (read-only)"));
  EXPECT_EQ(dev.open_fds, 0);
}

TEST(V4l2CaptureTestDouble, DroppedFramesAreCountedFromTheSequence) {
  FakeV4l2Device dev;
  dev.skip_sequence_before = {2};
  V4l2Capture c(dev, Request());
  CaptureRecord rec;
  c.Next(&rec);
  c.Next(&rec);
  EXPECT_EQ(rec.dropped_before, 0);
  c.Next(&rec);
  EXPECT_EQ(rec.dropped_before, 1);
  EXPECT_EQ(rec.sequence, 3u);
}

TEST(V4l2CaptureTestDouble, EveryErrorNamesTheDeviceAndWhatIsAccepted) {
  {
    FakeV4l2Device dev;
    CaptureRequest r = Request();
    r.device_path = "/dev/video9";
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("/dev/video9: --device: no such device (got /dev/video9; accepted: an existing V4L2 node"));
  }
  {
    FakeV4l2Device dev;
    dev.open_errno = EBUSY;
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("/dev/video7: --device: device busy"));
  }
  {
    FakeV4l2Device dev;
    dev.sfmt_errno = EBUSY;
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("/dev/video7: VIDIOC_S_FMT: device busy (another program is streaming from it)"));
    EXPECT_EQ(dev.open_fds, 0);
  }
  {
    FakeV4l2Device dev;
    dev.reqbufs_errno = EBUSY;
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("/dev/video7: VIDIOC_REQBUFS: device busy"));
    EXPECT_EQ(dev.open_fds, 0);
  }
  {
    FakeV4l2Device dev;
    dev.is_v4l2 = false;
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("/dev/video7: VIDIOC_QUERYCAP: not a V4L2 device"));
    EXPECT_EQ(dev.open_fds, 0);
  }
  {
    FakeV4l2Device dev;
    dev.caps = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
    EXPECT_THAT(CaptureError(dev, Request()),
                HasSubstr("/dev/video7: VIDIOC_QUERYCAP: not a video capture device (got Test double camera (fake); accepted: a single-planar capture device"));
  }
  {
    FakeV4l2Device dev;
    dev.caps = V4L2_CAP_VIDEO_CAPTURE;
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("device cannot stream"));
  }
  {
    FakeV4l2Device dev;
    CaptureRequest r = Request();
    r.format = "YUYV";
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("/dev/video7: --format: unsupported pixel format (got YUYV; accepted: SRGGB8,"));
    r.format = "SBGGR10P";
    EXPECT_THAT(CaptureError(dev, r),
                HasSubstr("/dev/video7: --format: format not offered by the device (got SBGGR10P; accepted: SGRBG12P, SGRBG12)"));
    r.format = "";
    dev.fmt_.pixelformat = MakeFourcc('Y', 'U', 'Y', 'V');
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("the device's current format is not a raw format starsim reads"));
  }
  {
    FakeV4l2Device dev;
    CaptureRequest r = Request();
    r.width_px = 100;
    r.height_px = 100;
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("--width/--height: size not supported by the driver (it offered 64x48) (got 100x100; accepted: 64x48, 32x16)"));
  }
  {
    FakeV4l2Device dev;
    dev.controls.erase(V4L2_CID_GAIN);
    CaptureRequest r = Request();
    r.gain = 4;
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("/dev/video7: --gain: the device has no gain control (V4L2_CID_GAIN or V4L2_CID_ANALOGUE_GAIN) (got 4; accepted: controls present: White Balance Temperature, Auto Exposure,"));
  }
  {
    FakeV4l2Device dev;
    dev.controls.erase(V4L2_CID_EXPOSURE_ABSOLUTE);
    dev.AddControl(V4L2_CID_EXPOSURE, "Exposure", V4L2_CTRL_TYPE_INTEGER, 1, 2000, 500);
    CaptureRequest r = Request();
    r.exposure_us = 1000;
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("--exposure-us: the device has no V4L2_CID_EXPOSURE_ABSOLUTE control (it has V4L2_CID_EXPOSURE in driver units: use --exposure-raw)"));
    r.exposure_us.reset();
    r.exposure_raw = 700;
    V4l2Capture c(dev, r);
    EXPECT_EQ(c.Next().meta.extra.at("v4l2_exposure"), "700");
  }
  {
    FakeV4l2Device dev;
    CaptureRequest r = Request();
    r.exposure_us = 2e6;  // 2 s; the control stops at 1 s
    EXPECT_THAT(CaptureError(dev, r), HasSubstr("--exposure-us: out of the range of control Exposure Time, Absolute (got 2000000 us; accepted: [100, 1000000] us in steps of 100 us)"));
  }
  {
    FakeV4l2Device dev;
    dev.stall_after = 2;
    EXPECT_THAT(CaptureError(dev, Request(), 3), HasSubstr("/dev/video7: VIDIOC_DQBUF: dequeue timeout: no frame within 10 ms (got frame 2;"));
    EXPECT_EQ(dev.open_fds, 0);
    EXPECT_EQ(dev.mapped, 0);
    EXPECT_FALSE(dev.streaming);
  }
  {
    FakeV4l2Device dev;
    dev.error_frames = {1};
    EXPECT_THAT(CaptureError(dev, Request(), 2), HasSubstr("/dev/video7: VIDIOC_DQBUF: corrupt buffer (V4L2_BUF_FLAG_ERROR: the transfer failed) (got frame 1, sequence 1"));
  }
  {
    FakeV4l2Device dev;
    dev.short_frames = {0};
    EXPECT_THAT(CaptureError(dev, Request()), HasSubstr("/dev/video7 frame 0: SGRBG12P image: short buffer (got 2400 bytes; accepted: >= 4796 bytes"));
  }
}

std::vector<fs::path> FitsIn(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".fits") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(V4l2CaptureTestDouble, CaptureToFolderWritesFramesOrNothing) {
  const fs::path dir = fs::temp_directory_path() / ("starsim_v4l2_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    FakeV4l2Device dev;
    EXPECT_EQ(CaptureToFolder(dev, Request(), 3, dir.string(), {}), 3);
    const auto files = FitsIn(dir);
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[2].filename(), "capture_000002.fits");
    const Frame f = ReadFits(files[1]);
    EXPECT_EQ(f.dn.data, dev.Scene(1).data);
    EXPECT_EQ(f.meta.bayer, BayerPattern::kGRBG);
    EXPECT_EQ(f.meta.source, "v4l2:/dev/video7");
    EXPECT_DOUBLE_EQ(f.meta.black_level_dn, 42);
    std::ifstream csv(dir / "capture_frames.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    EXPECT_EQ(header, "file,frame_index,sequence,timestamp_utc,timestamp_s,bytes_used,dropped_before,exposure_s,v4l2_exposure,v4l2_gain,temperature_c");
    EXPECT_THAT(row, HasSubstr("capture_000000.fits,0,0,"));
  }
  fs::remove_all(dir);
  {
    FakeV4l2Device dev;
    dev.stall_after = 2;  // the third frame never comes
    FrameFolderOptions o;
    o.prefix = "grid_8x6_";
    o.digits = 3;
    try {
      CaptureToFolder(dev, Request(), 3, dir.string(), o);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("dequeue timeout"));
    }
    EXPECT_TRUE(FitsIn(dir).empty());  // no partial output: not even the two good frames
    EXPECT_FALSE(fs::exists(dir / "grid_8x6_frames.csv"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);  // staging removed
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace starsim::detector
