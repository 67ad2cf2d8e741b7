// Frame file formats: FITS, OpenEXR, PNG (detector/fits_io.h, exr_io.h, png_io.h).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "detector/exr_io.h"
#include "detector/fits_io.h"
#include "detector/png_io.h"

namespace starsim::detector {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64;
constexpr int kHeight = 48;

// 64x48 DN spanning 0..4095 (12-bit), with a few saturated 65535 pixels.
Image<uint16_t> TestDn() {
  Image<uint16_t> dn(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      dn.at(x, y) = static_cast<uint16_t>((x * 97 + y * 131 + x * y * 7) % 4096);
    }
  }
  dn.at(0, 0) = 0;
  dn.at(1, 0) = 4095;
  dn.at(5, 3) = 65535;
  dn.at(kWidth - 1, kHeight - 1) = 65535;
  dn.at(kWidth - 1, 0) = 1;  // distinguishes x from y and top from bottom
  return dn;
}

Frame TestFrame() {
  Frame f;
  f.dn = TestDn();
  FrameMetadata& m = f.meta;
  m.source = "v4l2:/dev/video2";
  m.camera_model = "thesis prototype (MT9P031-class)";
  m.frame_index = 123456789012;  // beyond int32
  m.timestamp_utc = "2024-03-05T21:14:07.125Z";
  m.exposure_s = 0.0375;
  m.gain_dn_per_e = 0.37;
  m.black_level_dn = 168.5;
  m.saturation_dn = 4087;
  m.temperature_c = -12.25;
  m.adc_bits = 12;
  m.bayer = BayerPattern::kRGGB;
  m.pitch_x_m = 2.2e-6;
  m.pitch_y_m = 3.45e-6;
  m.sensor_width_px = 2592;
  m.sensor_height_px = 1944;
  m.origin_x_px = 101;  // odd: the window starts on the other CFA column
  m.origin_y_px = 37;
  m.extra = {
      {"exposure_absolute", "375"}, {"scenario_hash", "9f3a0c17e2b4"}, {"Mixed Case", "a=b"}};
  return f;
}

void ExpectMetadataEq(const FrameMetadata& a, const FrameMetadata& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.camera_model, b.camera_model);
  EXPECT_EQ(a.frame_index, b.frame_index);
  EXPECT_EQ(a.timestamp_utc, b.timestamp_utc);
  EXPECT_EQ(a.exposure_s, b.exposure_s);
  EXPECT_EQ(a.gain_dn_per_e, b.gain_dn_per_e);
  EXPECT_EQ(a.black_level_dn, b.black_level_dn);
  EXPECT_EQ(a.saturation_dn, b.saturation_dn);
  EXPECT_EQ(a.temperature_c, b.temperature_c);
  EXPECT_EQ(a.adc_bits, b.adc_bits);
  EXPECT_EQ(a.bayer, b.bayer);
  EXPECT_EQ(a.pitch_x_m, b.pitch_x_m);
  EXPECT_EQ(a.pitch_y_m, b.pitch_y_m);
  EXPECT_EQ(a.sensor_width_px, b.sensor_width_px);
  EXPECT_EQ(a.sensor_height_px, b.sensor_height_px);
  EXPECT_EQ(a.origin_x_px, b.origin_x_px);
  EXPECT_EQ(a.origin_y_px, b.origin_y_px);
  EXPECT_EQ(a.extra, b.extra);
}

void ExpectImageEq(const Image<uint16_t>& a, const Image<uint16_t>& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(a.data, b.data);
}

template <typename F>
std::string InputErrorMessage(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return "";
}

#define EXPECT_INPUT_ERROR_NAMING(statement, name)                 \
  do {                                                             \
    std::string message_ = InputErrorMessage([&] { statement; });  \
    EXPECT_NE(message_.find(name), std::string::npos) << message_; \
  } while (0)

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("starsim_file_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ExpectNoTempFiles();
    fs::remove_all(dir_);
  }

  fs::path Path(const std::string& name) const { return dir_ / name; }

  void ExpectNoTempFiles() const {
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
          << "temporary file left behind: " << entry.path();
    }
  }

  // Copies the first `bytes` of from into a new file to.
  void Truncate(const fs::path& from, const fs::path& to, uintmax_t bytes) const {
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    fs::resize_file(to, bytes);
  }

  void FlipBytes(const fs::path& p, uintmax_t begin, uintmax_t count) const {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    for (uintmax_t i = begin; i < begin + count; ++i) {
      f.seekg(static_cast<std::streamoff>(i));
      char c = 0;
      f.get(c);
      f.seekp(static_cast<std::streamoff>(i));
      f.put(static_cast<char>(c ^ 0x5a));
    }
  }

  fs::path dir_;
};

std::vector<FitsCard> WcsCards(double star_x_px, double star_y_px) {
  return {
      {"CTYPE1", std::string("RA---TAN"), "gnomonic projection"},
      {"CTYPE2", std::string("DEC--TAN"), ""},
      {"CRVAL1", 83.8221, "[deg] RA at CRPIX"},
      {"CRVAL2", -5.3911, "[deg] Dec at CRPIX"},
      {"CRPIX1", FitsPixelFromImage(star_x_px), "FITS pixel of CRVAL"},
      {"CRPIX2", FitsPixelFromImage(star_y_px), ""},
      {"CDELT1", -0.01, "[deg/px]"},
      {"CDELT2", 0.01, "[deg/px]"},
      {"NSTARS", int64_t{17}, "stars in the field"},
      {"SYNTHET", true, "synthetic frame"},
      {"LONGNOTE", std::string(150, 'x') + " end", "a string longer than one card"},
      {"HISTORY", std::string("rendered by starsim file_io_test"), ""},
  };
}

// --- header reals ---------------------------------------------------------

TEST(FitsRealTest, FormatsShortestDecimalAndMovesThePointExactly) {
  EXPECT_EQ(FormatFitsReal(0.1), "0.1");
  EXPECT_EQ(FormatFitsReal(1.0), "1.0");
  EXPECT_EQ(FormatFitsReal(-0.125), "-0.125");
  EXPECT_EQ(FormatFitsReal(123456.0), "123456.0");
  EXPECT_EQ(FormatFitsReal(1e-9), "1.0E-09");
  EXPECT_EQ(FormatFitsReal(6.02214076e23), "6.02214076E+23");
  EXPECT_EQ(FormatFitsReal(0.0), "0.0");
  EXPECT_EQ(FormatFitsReal(2.2e-6, 6), "2.2");
  EXPECT_EQ(FormatFitsReal(3.45e-6, 6), "3.45");
  EXPECT_EQ(ParseFitsReal("2.2", -6), 2.2e-6);
  EXPECT_EQ(ParseFitsReal(" 1.5D+03 "), 1500.0);
  EXPECT_EQ(ParseFitsReal("-.5E-1"), -0.05);
  EXPECT_EQ(ParseFitsReal("12"), 12.0);
  EXPECT_FALSE(ParseFitsReal("'abc'").has_value());
  EXPECT_FALSE(ParseFitsReal("T").has_value());
  EXPECT_FALSE(ParseFitsReal("1.0E").has_value());
  EXPECT_FALSE(ParseFitsReal("1E999").has_value());
  EXPECT_FALSE(ParseFitsReal("").has_value());

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 5000; ++i) {
    const double v = std::ldexp(mantissa(rng), exponent(rng));
    for (int k : {-6, 0, 6}) {
      ASSERT_EQ(ParseFitsReal(FormatFitsReal(v, k), -k), v) << FormatFitsReal(v, k);
    }
  }
}

TEST(FitsRealTest, FitsPixelCoordinatesAreOneBasedAtPixelCentres) {
  EXPECT_EQ(FitsPixelFromImage(0.5), 1.0);  // centre of our pixel 0 is FITS pixel 1
  EXPECT_EQ(FitsPixelFromImage(63.5), 64.0);
  EXPECT_EQ(ImageFromFitsPixel(FitsPixelFromImage(20.25)), 20.25);
}

// --- FITS -------------------------------------------------------------------

TEST_F(FileIoTest, FitsRoundTripIsExact) {
  const Frame frame = TestFrame();
  const fs::path path = Path("frame.fits");
  WriteFits(path, frame, WcsCards(20.25, 30.75));
  ExpectNoTempFiles();
  const Frame back = ReadFits(path);
  ExpectImageEq(back.dn, frame.dn);
  ExpectMetadataEq(back.meta, frame.meta);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 2; ++x) EXPECT_EQ(back.ChannelOf(x, y), frame.ChannelOf(x, y));
  }
  // Overwriting an existing file works (cfitsio alone refuses).
  WriteFits(path, frame);
  EXPECT_EQ(ReadFits(path).dn.data, frame.dn.data);
}

TEST_F(FileIoTest, FitsMonochromeAndDefaultsRoundTrip) {
  Frame frame;
  frame.dn = TestDn();
  frame.meta.bayer = BayerPattern::kMono;
  frame.meta.sensor_width_px = kWidth;
  frame.meta.sensor_height_px = kHeight;
  WriteFits(Path("mono.fits"), frame);
  const Frame back = ReadFits(Path("mono.fits"));
  ExpectImageEq(back.dn, frame.dn);
  ExpectMetadataEq(back.meta, frame.meta);
}

TEST_F(FileIoTest, FitsRejectsCardsItCannotWrite) {
  const Frame frame = TestFrame();
  const fs::path path = Path("bad.fits");
  const std::vector<std::vector<FitsCard>> bad = {
      {{"crpix1", 1.0, ""}},                           // lower case
      {{"TOOLONGKEY", 1.0, ""}},                       // > 8 characters
      {{"EXPTIME", 1.0, ""}},                          // written from the metadata
      {{"EXTRA1", std::string("a=b"), ""}},            // reserved for meta.extra
      {{"NAXIS1", int64_t{3}, ""}},                    // structural
      {{"CRPIX1", std::nan(""), ""}},                  // not finite
      {{"OBSERVER", std::string("caf\xc3\xa9"), ""}},  // not ASCII
      {{"CRPIX1", 1.0, ""}, {"CRPIX1", 2.0, ""}},      // duplicate
      {{"HISTORY", 1.0, ""}},                          // commentary must be text
  };
  for (const auto& cards : bad) {
    EXPECT_INPUT_ERROR_NAMING(WriteFits(path, frame, cards), path.string());
    EXPECT_FALSE(fs::exists(path)) << cards[0].key;
  }
  Frame empty;
  EXPECT_INPUT_ERROR_NAMING(WriteFits(path, empty), path.string());
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(FileIoTest, MetadataThatCannotBeReadBackIsNotWritten) {
  const std::vector<std::pair<std::function<void(FrameMetadata&)>, std::string>> cases = {
      {[](FrameMetadata& m) { m.adc_bits = 0; }, "ADCBITS"},
      {[](FrameMetadata& m) { m.exposure_s = std::nan(""); }, "EXPTIME"},
      {[](FrameMetadata& m) { m.gain_dn_per_e = 0; }, "KSYS"},
      {[](FrameMetadata& m) { m.pitch_y_m = -1e-6; }, "YPIXSZ"},
      {[](FrameMetadata& m) { m.origin_x_px = -2; }, "XORGSUBF"},
  };
  for (const auto& [mutate, key] : cases) {
    Frame frame = TestFrame();
    mutate(frame.meta);
    EXPECT_INPUT_ERROR_NAMING(WriteFits(Path("m.fits"), frame), key);
    EXPECT_INPUT_ERROR_NAMING(WriteExr(Path("m.exr"), frame), key);
    EXPECT_FALSE(fs::exists(Path("m.fits")));
    EXPECT_FALSE(fs::exists(Path("m.exr")));
  }
  // FITS-only limits: ASCII strings, extra keys without '='.
  Frame frame = TestFrame();
  frame.meta.camera_model =
      "MT9P031\xe2\x80\x91"
      "class";
  EXPECT_INPUT_ERROR_NAMING(WriteFits(Path("m.fits"), frame), "INSTRUME");
  frame = TestFrame();
  frame.meta.extra["a=b"] = "c";
  EXPECT_INPUT_ERROR_NAMING(WriteFits(Path("m.fits"), frame), "meta.extra");
  EXPECT_FALSE(fs::exists(Path("m.fits")));
  const ExrContents back = (WriteExr(Path("m.exr"), frame), ReadExr(Path("m.exr")));
  EXPECT_EQ(back.frame.meta.extra, frame.meta.extra);
}

// Astropy reads our FITS with FITS pixel (1, 1) = our pixel (0, 0) and
// NAXIS1 = width; it also writes FITS files in other tools' conventions that
// ReadFits must accept (or reject cleanly). Our PNG files are decoded by a
// from-scratch decoder (stdlib zlib) to check byte order and the preview.
constexpr char kAstropyScript[] = R"PY(
import struct, sys, zlib
try:
    import numpy as np
    from astropy.io import fits
    from astropy.wcs import WCS
except ImportError:
    sys.exit(77)  # this interpreter lacks astropy: try the next one

fits_path, png_path, preview_path, outdir = sys.argv[1:5]
out = []
def put(key, *values):
    out.append(key + ' ' + ' '.join(str(v) for v in values))

with fits.open(fits_path, checksum=True) as hdul:  # raises on a CHECKSUM/DATASUM mismatch
    hdul.verify('exception')  # standard-conforming header
    put('checksum_cards', int('CHECKSUM' in hdul[0].header and 'DATASUM' in hdul[0].header))
    h, d = hdul[0].header, hdul[0].data
    put('shape', *d.shape)
    put('dtype', d.dtype)
    put('naxis1', h['NAXIS1'])
    put('pixels', *d.astype(np.int64).ravel().tolist())
    put('bitpix_bzero', h['BITPIX'], h['BZERO'])
    for k in ['EXPTIME', 'EGAIN', 'KSYS', 'XBAYROFF', 'YBAYROFF', 'XPIXSZ', 'YPIXSZ', 'XORGSUBF']:
        put(k, repr(float(h[k])))
    for k in ['BAYERPAT', 'DATE-OBS', 'LONGNOTE', 'ROWORDER']:
        put(k, h[k].replace(' ', '_'))
    px = WCS(h).world_to_pixel_values(h['CRVAL1'], h['CRVAL2'])  # 0-based
    put('wcs_px0', repr(float(px[0])), repr(float(px[1])))

def decode_png(path):
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n'
    pos, idat = 8, b''
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat += body
    assert interlace == 0
    raw = zlib.decompress(idat)
    bpp = {0: 1, 2: 3}[ctype] * depth // 8
    stride, prev, rows, i = w * bpp, bytearray(w * bpp), [], 0
    for y in range(h):
        f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, depth, ctype, b''.join(rows)

w, h, depth, ctype, px = decode_png(png_path)
put('png16_format', w, h, depth, ctype)
put('png16', *[px[2 * i] << 8 | px[2 * i + 1] for i in range(w * h)])  # big-endian
w, h, depth, ctype, px = decode_png(preview_path)
put('preview_format', w, h, depth, ctype)
put('preview', *px)

# Files as other tools write them.
ext = fits.PrimaryHDU((np.arange(48, dtype=np.int16) * 10).reshape(6, 8))  # BITPIX 16, no BZERO
ext.header['BAYERPAT'] = 'RGGB'
ext.header['XBAYROFF'] = 1
ext.header['YBAYROFF'] = 0
ext.header['EGAIN'] = 2.5
ext.header['EXPTIME'] = 1.5
ext.header['DATE-OBS'] = '2024-01-02T03:04:05'
ext.writeto(outdir + '/external.fits', overwrite=True)
# The same readout stored bottom-up: FITS row 1 is the last row read out.
up = fits.PrimaryHDU((np.arange(48, dtype=np.int16) * 10).reshape(6, 8)[::-1])
up.header['ROWORDER'] = 'BOTTOM-UP'
up.header['BAYERPAT'] = 'RGGB'
up.header['XBAYROFF'] = 1
up.header['YBAYROFF'] = 1  # FITS (1,1) is readout row 5, whose CFA row parity is 1 in RGGB of the top-down frame
up.add_checksum()
up.writeto(outdir + '/bottomup.fits', overwrite=True)
fits.PrimaryHDU(np.zeros((4, 5), dtype=np.float32)).writeto(outdir + '/float.fits', overwrite=True)
fits.PrimaryHDU(np.full((4, 5), -3, dtype=np.int16)).writeto(outdir + '/negative.fits', overwrite=True)
fits.PrimaryHDU(np.zeros((2, 4, 5), dtype=np.uint16)).writeto(outdir + '/cube.fits', overwrite=True)
print('\n'.join(out))
)PY";

// Runs `script args` with the first python3 that has astropy and numpy
// ($STARSIM_PYTHON, python3 on PATH, /usr/bin/python3; the script exits 77
// when its imports fail). Returns the exit status, or 77 if none has them.
int RunWithAstropyPython(const std::string& script_and_args, std::string* used) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("STARSIM_PYTHON")) candidates.emplace_back(env);
  candidates.insert(candidates.end(), {"python3", "/usr/bin/python3"});
  for (const std::string& python : candidates) {
    const int status = std::system((python + " " + script_and_args).c_str());
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) == 127)
      continue;  // no such program
    if (WEXITSTATUS(status) == 77) continue;
    *used = python;
    return WEXITSTATUS(status);
  }
  return 77;
}

std::map<std::string, std::vector<std::string>> ParseKeyedLines(const std::string& text) {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    while (words >> word) out[key].push_back(word);
  }
  return out;
}

std::vector<long> ToLongs(const std::vector<std::string>& words) {
  std::vector<long> v;
  for (const std::string& w : words) v.push_back(std::stol(w));
  return v;
}

TEST_F(FileIoTest, AstropyReadsOurFilesAndWeReadTheirs) {
  const Frame frame = TestFrame();
  const double star_x_px = 20.25, star_y_px = 30.75;
  WriteFits(Path("frame.fits"), frame, WcsCards(star_x_px, star_y_px));
  WritePng16(Path("frame.png"), frame.dn);
  PreviewOptions options;
  options.low_percentile = 0.0;
  options.high_percentile = 100.0;
  options.markers = {{10.5, 20.5, 4.0}};  // centred on pixel (10, 20)
  WritePreviewPng8(Path("preview.png"), frame.dn, options);
  { std::ofstream(Path("check.py")) << kAstropyScript; }
  const std::string args = Path("check.py").string() + " " + Path("frame.fits").string() + " " +
                           Path("frame.png").string() + " " + Path("preview.png").string() + " " +
                           dir_.string() + " > " + Path("out.txt").string() + " 2> " +
                           Path("err.txt").string();
  std::string python;
  const int status = RunWithAstropyPython(args, &python);
  if (status == 77) GTEST_SKIP() << "no python3 with astropy and numpy";
  ASSERT_EQ(status, 0) << python << " " << args << "\n" << std::ifstream(Path("err.txt")).rdbuf();
  std::stringstream text;
  text << std::ifstream(Path("out.txt")).rdbuf();
  auto out = ParseKeyedLines(text.str());

  // Orientation: numpy shape is (NAXIS2, NAXIS1) = (height, width) and
  // data[j, i] (FITS pixel (i + 1, j + 1)) is our pixel (i, j).
  EXPECT_EQ(ToLongs(out["shape"]), (std::vector<long>{kHeight, kWidth}));
  EXPECT_EQ(ToLongs(out["naxis1"]), std::vector<long>{kWidth});
  EXPECT_EQ(ToLongs(out["checksum_cards"]), std::vector<long>{1});  // and astropy verified them
  EXPECT_EQ(out["dtype"], std::vector<std::string>{"uint16"});
  EXPECT_EQ(ToLongs(out["bitpix_bzero"]), (std::vector<long>{16, 32768}));
  const std::vector<long> pixels = ToLongs(out["pixels"]);
  ASSERT_EQ(pixels.size(), frame.dn.data.size());
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      ASSERT_EQ(pixels[static_cast<size_t>(y) * kWidth + x], frame.dn.at(x, y)) << x << "," << y;
    }
  }
  EXPECT_EQ(std::stod(out["EXPTIME"].at(0)), frame.meta.exposure_s);
  EXPECT_EQ(std::stod(out["KSYS"].at(0)), frame.meta.gain_dn_per_e);
  EXPECT_DOUBLE_EQ(std::stod(out["EGAIN"].at(0)), 1.0 / frame.meta.gain_dn_per_e);
  EXPECT_EQ(std::stod(out["XPIXSZ"].at(0)), 2.2);
  EXPECT_EQ(std::stod(out["YPIXSZ"].at(0)), 3.45);
  EXPECT_EQ(std::stod(out["XORGSUBF"].at(0)), 101.0);
  EXPECT_EQ(std::stod(out["XBAYROFF"].at(0)), 1.0);
  EXPECT_EQ(std::stod(out["YBAYROFF"].at(0)), 1.0);
  EXPECT_EQ(out["BAYERPAT"].at(0), "RGGB");
  EXPECT_EQ(out["ROWORDER"].at(0), "TOP-DOWN");
  EXPECT_EQ(out["DATE-OBS"].at(0), "2024-03-05T21:14:07.125");
  EXPECT_EQ(out["LONGNOTE"].at(0), std::string(150, 'x') + "_end");  // CONTINUE cards
  // CRPIX from FitsPixelFromImage: astropy's 0-based pixel of CRVAL is our
  // continuous coordinate minus 0.5 (numpy index of the pixel centre).
  ASSERT_EQ(out["wcs_px0"].size(), 2u);
  EXPECT_NEAR(std::stod(out["wcs_px0"][0]) + 0.5, star_x_px, 1e-9);
  EXPECT_NEAR(std::stod(out["wcs_px0"][1]) + 0.5, star_y_px, 1e-9);

  // PNG: big-endian raw DN.
  EXPECT_EQ(ToLongs(out["png16_format"]), (std::vector<long>{kWidth, kHeight, 16, 0}));
  const std::vector<long> png = ToLongs(out["png16"]);
  ASSERT_EQ(png.size(), frame.dn.data.size());
  for (size_t i = 0; i < png.size(); ++i) ASSERT_EQ(png[i], frame.dn.data[i]) << i;

  // Preview: grey stretch from min (0 -> black) to max (65535 -> white), a
  // green ring of radius 4 around the centre of pixel (10, 20).
  EXPECT_EQ(ToLongs(out["preview_format"]), (std::vector<long>{kWidth, kHeight, 8, 2}));
  const std::vector<long> rgb = ToLongs(out["preview"]);
  ASSERT_EQ(rgb.size(), 3 * frame.dn.data.size());
  auto pixel = [&](int x, int y) {
    const size_t i = 3 * (static_cast<size_t>(y) * kWidth + x);
    return std::vector<long>{rgb[i], rgb[i + 1], rgb[i + 2]};
  };
  EXPECT_EQ(pixel(0, 0), (std::vector<long>{0, 0, 0}));
  EXPECT_EQ(pixel(5, 3), (std::vector<long>{255, 255, 255}));
  const long mid = std::lround(255.0 * std::sqrt(4095.0 / 65535.0));
  EXPECT_EQ(pixel(1, 0), (std::vector<long>{mid, mid, mid}));
  for (auto [x, y] : {std::pair{14, 20}, std::pair{6, 20}, std::pair{10, 16}, std::pair{10, 24}}) {
    EXPECT_EQ(pixel(x, y), (std::vector<long>{0, 255, 0})) << x << "," << y;
  }
  const std::vector<long> centre = pixel(10, 20);
  EXPECT_TRUE(centre[0] == centre[1] && centre[1] == centre[2]) << "centre is not marked";

  // A file in other tools' conventions: signed 16-bit, EGAIN only, a CFA
  // offset without a window origin, DATE-OBS without a zone.
  const Frame ext = ReadFits(Path("external.fits"));
  ASSERT_EQ(ext.width(), 8);
  ASSERT_EQ(ext.height(), 6);
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(ext.dn.at(x, y), (y * 8 + x) * 10);
      EXPECT_EQ(ext.ChannelOf(x, y), ChannelAt(BayerPattern::kRGGB, x + 1, y));
    }
  }
  // ROWORDER = BOTTOM-UP reads back in readout order with the same colours,
  // and astropy's CHECKSUM verifies.
  const Frame up = ReadFits(Path("bottomup.fits"));
  ASSERT_EQ(up.height(), 6);
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      EXPECT_EQ(up.dn.at(x, y), (y * 8 + x) * 10) << x << "," << y;
      EXPECT_EQ(up.ChannelOf(x, y), ChannelAt(BayerPattern::kRGGB, x + 1, y)) << x << "," << y;
    }
  }
  EXPECT_DOUBLE_EQ(ext.meta.gain_dn_per_e, 0.4);
  EXPECT_EQ(ext.meta.exposure_s, 1.5);
  EXPECT_EQ(ext.meta.timestamp_utc, "2024-01-02T03:04:05Z");
  EXPECT_EQ(ext.meta.sensor_width_px, 8);
  EXPECT_INPUT_ERROR_NAMING(ReadFits(Path("float.fits")), "BITPIX");
  EXPECT_INPUT_ERROR_NAMING(ReadFits(Path("negative.fits")), "0..65535");
  EXPECT_INPUT_ERROR_NAMING(ReadFits(Path("cube.fits")), "NAXIS");
}

// --- OpenEXR ----------------------------------------------------------------

TEST_F(FileIoTest, ExrRoundTripIsExact) {
  const Frame frame = TestFrame();
  Image<float> expected(kWidth, kHeight), background(kWidth, kHeight);
  for (int64_t i = 0; i < expected.size(); ++i) {
    expected.data[i] = static_cast<float>(frame.dn.data[i]) / 0.37f + 0.123f;
    background.data[i] = static_cast<float>(i) * 1e-3f;
  }
  expected.data[7] = std::numeric_limits<float>::denorm_min();
  expected.data[8] = std::numeric_limits<float>::max();
  expected.data[9] = -0.0f;
  const std::map<std::string, std::string> attributes = {
      {"truth_json", R"({"stars": [{"id": 24436, "x_px": 20.25, "y_px": 30.75}]})"},
      {"comments", "synthetic frame, seed 42"}};
  const fs::path path = Path("frame.exr");
  WriteExr(path, frame, {{"expected_e", &expected}, {"background_e", &background}}, attributes);
  ExpectNoTempFiles();
  const ExrContents back = ReadExr(path);
  ExpectImageEq(back.frame.dn, frame.dn);
  ExpectMetadataEq(back.frame.meta, frame.meta);
  EXPECT_EQ(back.string_attributes, attributes);
  ASSERT_EQ(back.layers.size(), 2u);
  for (const auto& [name, image] :
       {std::pair{"expected_e", &expected}, std::pair{"background_e", &background}}) {
    const Image<float>& got = back.layers.at(name);
    ASSERT_EQ(got.width, kWidth);
    ASSERT_EQ(got.height, kHeight);
    EXPECT_EQ(std::memcmp(got.data.data(), image->data.data(), image->data.size() * sizeof(float)),
              0)
        << name;
  }

  // Small frame index (int attribute), no layers, mono.
  Frame small;
  small.dn = TestDn();
  small.meta.frame_index = -3;
  small.meta.bayer = BayerPattern::kMono;
  WriteExr(path, small);
  const ExrContents back2 = ReadExr(path);
  ExpectImageEq(back2.frame.dn, small.dn);
  EXPECT_EQ(back2.frame.meta.frame_index, -3);
  EXPECT_EQ(back2.frame.meta.bayer, BayerPattern::kMono);
  EXPECT_TRUE(back2.layers.empty());
  EXPECT_TRUE(back2.string_attributes.empty());
}

TEST_F(FileIoTest, ExrRejectsBadLayersAndAttributes) {
  const Frame frame = TestFrame();
  const fs::path path = Path("bad.exr");
  Image<float> wrong_size(kWidth - 1, kHeight), ok(kWidth, kHeight);
  EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame, {{"expected_e", &wrong_size}}), "expected_e");
  EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame, {{"dn", &ok}}), path.string());
  EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame, {{"a", &ok}, {"a", &ok}}), path.string());
  EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame, {{"", &ok}}), path.string());
  for (const char* name : {"channels", "EXPTIME", "extra.foo", "dataWindow"}) {
    EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame, {}, {{name, "x"}}), name);
  }
  EXPECT_FALSE(fs::exists(path));
}

// OpenEXR 3.1 trusts the sizes a header declares (fuzz/README.md): ReadExr
// walks the header first. Each edit below makes a well-formed file lie about
// one size; each must be refused by name before OpenEXR allocates anything.
TEST_F(FileIoTest, ExrHeaderThatLiesAboutSizesIsRefusedBeforeOpenExrReadsIt) {
  const fs::path good = Path("good.exr");
  WriteExr(good, TestFrame());
  const std::string bytes = ReadFileToString(good);
  // The int32 after "name\0type\0" is the attribute's size; its value follows.
  const auto at = [&](const std::string& name_and_type) {
    const size_t pos = bytes.find(name_and_type);
    EXPECT_NE(pos, std::string::npos) << name_and_type;
    return pos + name_and_type.size();
  };
  const auto edited = [&](size_t offset, int32_t value, const std::string& file) {
    std::string b = bytes;
    std::memcpy(b.data() + offset, &value, 4);  // little-endian, as the file
    std::ofstream(Path(file), std::ios::binary) << b;
    return Path(file);
  };
  const std::string bayer(std::string("BAYERPAT\0string\0", 16));
  EXPECT_INPUT_ERROR_NAMING(ReadExr(edited(at(bayer), 0x7fffff00, "huge_string.exr")),
                            "BAYERPAT: corrupt OpenEXR header: attribute size beyond the end of the file");
  const std::string window(std::string("dataWindow\0box2i\0", 17));
  EXPECT_INPUT_ERROR_NAMING(ReadExr(edited(at(window), 12, "short_box.exr")),
                            "dataWindow: corrupt OpenEXR header: the value does not fill its declared size");
  EXPECT_INPUT_ERROR_NAMING(ReadExr(edited(at(window) + 4 + 8, 1 << 19, "huge_window.exr")),
                            "dataWindow: image larger than the file can hold");
  const std::string channels(std::string("channels\0chlist\0", 16));
  int32_t chlist_size;
  std::memcpy(&chlist_size, bytes.data() + at(channels), 4);
  EXPECT_INPUT_ERROR_NAMING(ReadExr(edited(at(channels), chlist_size - 1, "short_chlist.exr")),
                            "channels: corrupt OpenEXR header: the value does not fill its declared size");
}

// --- PNG --------------------------------------------------------------------

TEST_F(FileIoTest, Png16RoundTripIsExact) {
  const Image<uint16_t> dn = TestDn();
  const fs::path path = Path("frame.png");
  WritePng16(path, dn);
  ExpectNoTempFiles();
  ExpectImageEq(ReadPng16(path), dn);
}

TEST_F(FileIoTest, PreviewValidatesOptionsAndIsNotRaw) {
  const Image<uint16_t> dn = TestDn();
  const fs::path path = Path("preview.png");
  PreviewOptions options;
  options.markers = {{3.5, 4.5, 2.0}, {-100.0, 1e9, 50.0}};  // the second is off the image
  WritePreviewPng8(path, dn, options);
  // An 8-bit RGB file is not a raw frame.
  EXPECT_INPUT_ERROR_NAMING(ReadPng16(path), "16-bit greyscale");
  fs::remove(path);

  auto bad = [](auto mutate) {
    PreviewOptions o;
    mutate(o);
    return o;
  };
  const std::vector<std::pair<PreviewOptions, std::string>> cases = {
      {bad([](PreviewOptions& o) { o.low_percentile = -1; }), "low_percentile"},
      {bad([](PreviewOptions& o) { o.high_percentile = 101; }), "high_percentile"},
      {bad([](PreviewOptions& o) { o.low_percentile = 50, o.high_percentile = 40; }),
       "high_percentile"},
      {bad([](PreviewOptions& o) { o.gamma = 0; }), "gamma"},
      {bad([](PreviewOptions& o) {
         o.markers = {{1, 1, -2}};
       }),
       "markers[0].radius_px"},
      {bad([](PreviewOptions& o) {
         o.markers = {{1, 1, 1}, {std::nan(""), 1, 1}};
       }),
       "markers[1].x_px"},
  };
  for (const auto& [o, key] : cases) {
    EXPECT_INPUT_ERROR_NAMING(WritePreviewPng8(path, dn, o), key);
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_INPUT_ERROR_NAMING(WritePng16(path, Image<uint16_t>()), path.string());
}

// --- failures common to all formats ----------------------------------------

TEST_F(FileIoTest, UnwritableDestinationThrowsAndLeavesNoFile) {
  const Frame frame = TestFrame();
  // Root ignores permission bits, but nothing can be created under a device.
  const fs::path under_dev_null = "/dev/null/starsim/frame";
  // A destination that is a directory: the temporary file is written, the
  // rename onto the directory fails, and the temporary file must go.
  const fs::path is_directory = Path("a_directory");
  fs::create_directories(is_directory / "child");
  for (const fs::path& base : {under_dev_null, is_directory}) {
    for (const std::string ext : {".fits", ".exr", ".png", ".preview.png"}) {
      fs::path path = base;
      path += ext;
      if (base == is_directory) path = is_directory;
      SCOPED_TRACE(path.string() + " " + ext);
      if (ext == ".fits") EXPECT_INPUT_ERROR_NAMING(WriteFits(path, frame), path.string());
      if (ext == ".exr") EXPECT_INPUT_ERROR_NAMING(WriteExr(path, frame), path.string());
      if (ext == ".png") EXPECT_INPUT_ERROR_NAMING(WritePng16(path, frame.dn), path.string());
      if (ext == ".preview.png") {
        EXPECT_INPUT_ERROR_NAMING(WritePreviewPng8(path, frame.dn, {}), path.string());
      }
      std::error_code ec;
      if (base == under_dev_null) {
        EXPECT_FALSE(fs::exists(path, ec));
      }
      EXPECT_TRUE(fs::is_directory(is_directory / "child"));
    }
  }
}

TEST_F(FileIoTest, TruncatedOrCorruptFilesThrowNamingTheFile) {
  const Frame frame = TestFrame();
  Image<float> layer(kWidth, kHeight, 1.5f);
  WriteFits(Path("good.fits"), frame);
  WriteExr(Path("good.exr"), frame, {{"expected_e", &layer}});
  WritePng16(Path("good.png"), frame.dn);
  std::ofstream(Path("garbage.bin")) << "this is not an image file, just some text\n";

  struct Case {
    std::string name;
    std::function<void(const fs::path&)> read;
  };
  const std::vector<Case> formats = {
      {"fits", [](const fs::path& p) { ReadFits(p); }},
      {"exr", [](const fs::path& p) { ReadExr(p); }},
      {"png", [](const fs::path& p) { ReadPng16(p); }},
  };
  // FITS carries CHECKSUM/DATASUM: flipped pixel bytes are caught by name.
  {
    const fs::path flipped = Path("pixels_flipped.fits");
    fs::copy_file(Path("good.fits"), flipped);
    FlipBytes(flipped, fs::file_size(flipped) - 100, 2);
    EXPECT_INPUT_ERROR_NAMING(ReadFits(flipped), "checksum mismatch");
  }
  for (const Case& format : formats) {
    SCOPED_TRACE(format.name);
    const fs::path good = Path("good." + format.name);
    const uintmax_t size = fs::file_size(good);
    std::vector<fs::path> bad;
    for (uintmax_t keep : {uintmax_t{0}, uintmax_t{20}, size / 3, size / 2, size - 10, size - 1}) {
      const fs::path p = Path("cut" + std::to_string(keep) + "." + format.name);
      Truncate(good, p, keep);
      bad.push_back(p);
    }
    const fs::path flipped = Path("flipped." + format.name);
    fs::copy_file(good, flipped);
    FlipBytes(flipped, size / 2, 64);
    bad.push_back(flipped);
    bad.push_back(Path("garbage.bin"));
    bad.push_back(Path("missing." + format.name));
    for (const fs::path& p : bad) EXPECT_INPUT_ERROR_NAMING(format.read(p), p.string());
  }
}

}  // namespace
}  // namespace starsim::detector
