// SPDX-License-Identifier: Apache-2.0
// crease.read_image, read_vector_image, write_image, write_vector_image and the ImageFile they
// return: the project's own reading and writing (io/image_file.h, io/data_image_file.h), so an
// array read here holds the bits the CLI computes with.
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "io/atomic_output.h"
#include "io/data_image_file.h"
#include "io/image_file.h"
#include "nodes/error.h"
#include "python/bindings.h"
#include "python/image_arrays.h"
#include "python/metadata.h"

namespace crease::python {
namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

/// A file's pixels (as an array owning them) and its header.
struct PyImageFile {
  py::array pixels;
  ImageHeader header;
  fs::path path;
};

using Window = std::tuple<int, int, int, int>;
Window window_tuple(const Rect& r) {
  return {r.x0, r.y0, r.x1, r.y1};
}

PyImageFile image_file(ImageFile file, const fs::path& path) {
  PyImageFile result{py::none(), std::move(file.header), path};
  result.pixels = image_array(std::move(file.pixels));
  return result;
}

/// Channel names for an array of `channels` channels written without any: the conventional
/// names of grey, grey + alpha, RGB and RGBA.
std::vector<std::string> default_channel_names(int channels) {
  switch (channels) {
    case 1:
      return {"Y"};
    case 2:
      return {"Y", "A"};
    case 3:
      return {"R", "G", "B"};
    case 4:
      return {"R", "G", "B", "A"};
    default:
      throw_bad_input(fmt::format(
          "write_image: {} channels have no conventional names; give channels=[...]", channels));
  }
}

/// `pixels`'s view moved to `window` (same memory, same size): an array has no origin, the file
/// it is written like does.
ConstImageView placed(const ConstImageView& pixels, const Rect& window) {
  return {pixels.pixel(pixels.bounds().x0, pixels.bounds().y0), window, pixels.channels(),
          pixels.row_stride(), pixels.pixel_stride()};
}

void write_image_file(const fs::path& path, const py::handle& pixels, const PyImageFile* like,
                      const std::optional<std::vector<std::string>>& channels,
                      const std::optional<std::string>& colorspace,
                      const std::optional<py::dict>& metadata, const std::string& type,
                      const std::string& compression, int tile_size) {
  const InputImage in = input_image(pixels, "pixels", 1, 4096);
  const Rect size = in.view.bounds();
  ImageHeader header;
  if (like) {
    header = like->header;
    const Rect& dw = header.data_window;
    if (dw.width() != size.width() || dw.height() != size.height())
      throw_bad_input(
          fmt::format("write_image: the pixels are {}×{}, the file they are written "
                      "like ({}) holds {}×{}",
                      size.width(), size.height(), like->path.string(), dw.width(), dw.height()));
  } else {
    header.data_window = header.display_window = size;
  }
  const int count = in.view.channels();
  if (channels) {
    if (int(channels->size()) != count)
      throw_bad_input(
          fmt::format("write_image: {} channel names for {} channels", channels->size(), count));
    header.channel_names = *channels;
  } else if (int(header.channel_names.size()) != count) {
    header.channel_names = default_channel_names(count);
  }
  if (colorspace) header.colorspace = *colorspace;
  if (metadata) set_metadata(header.metadata, *metadata, "metadata");
  WriteOptions options;
  options.type = pixel_type_named(type, "type");
  options.compression = compression;
  if (tile_size < 0) throw_bad_input("write_image: tile_size must be 0 (scanlines) or positive");
  options.tile_size = tile_size;
  py::gil_scoped_release release;
  AtomicOutput out(path, {});
  write_image(out, placed(in.view, header.data_window), header, options);
}

}  // namespace

void bind_images(py::module_& m) {
  py::class_<PyImageFile>(m, "ImageFile",
                          "An image file's pixels and header, as read_image returns them.")
      .def_readonly("pixels", &PyImageFile::pixels,
                    "float32 array (height, width, channels) of the data window, row 0 the top "
                    "row; its memory is the image read, not a copy")
      .def_readonly("path", &PyImageFile::path, "the file read")
      .def_property_readonly(
          "channels", [](const PyImageFile& f) { return f.header.channel_names; },
          "channel names, in the array's order")
      .def_property_readonly(
          "channel_types",
          [](const PyImageFile& f) {
            std::vector<std::string> types;
            for (PixelType t : f.header.channel_types) types.emplace_back(to_string(t));
            return types;
          },
          "each channel's stored type: uint8, uint16, half, float or other")
      .def_property_readonly(
          "colorspace", [](const PyImageFile& f) { return f.header.colorspace; },
          "the colour space the file declares (\"\" when it declares none)")
      .def_property_readonly(
          "data_window", [](const PyImageFile& f) { return window_tuple(f.header.data_window); },
          "(x0, y0, x1, y1), exclusive ends, y down: where the pixels lie")
      .def_property_readonly(
          "display_window",
          [](const PyImageFile& f) { return window_tuple(f.header.display_window); },
          "(x0, y0, x1, y1): the frame the pixels belong to")
      .def_property_readonly(
          "format", [](const PyImageFile& f) { return f.header.format; },
          "OpenImageIO's format name: openexr, png, tiff, ...")
      .def_property_readonly("subimage_name",
                             [](const PyImageFile& f) { return f.header.subimage_name; })
      .def_property_readonly(
          "metadata", [](const PyImageFile& f) { return metadata_dict(f.header.metadata); },
          "every other attribute, name to value (a new dict each time)")
      .def("__repr__", [](const PyImageFile& f) {
        const Rect& w = f.header.data_window;
        return fmt::format("<crease.ImageFile {} {}×{} [{}] {}>", f.path.string(), w.width(),
                           w.height(), fmt::join(f.header.channel_names, ","),
                           f.header.colorspace.empty() ? "no colour space" : f.header.colorspace);
      });

  m.def(
      "read_image",
      [](const fs::path& path, const std::string& channels, const std::string& subimage) {
        ImageFile file;
        {
          py::gil_scoped_release release;
          file = read_image(path, {channels, subimage});
        }
        return image_file(std::move(file), path);
      },
      py::arg("path"), py::arg("channels") = "", py::arg("subimage") = "",
      R"(Reads an image file's pixels as float32, as stored (no colour transform).

channels: comma-separated names or layers ("N" or "N.x,N.y,N.z"), in that order; "" reads
every channel. subimage: an EXR part's index or name; "" the first.
Raises BadInput naming the file when it is missing, truncated or corrupt, or lacks a channel.)");

  m.def(
      "read_vector_image",
      [](const fs::path& path, const std::string& channels) {
        ImageFile file;
        {
          py::gil_scoped_release release;
          file = read_vector_image(path, channels);
        }
        return image_file(std::move(file), path);
      },
      py::arg("path"), py::arg("channels") = "",
      R"(Reads a normal or difference map as crease diff and apply do: four channels,
xyz and validity (A = 1 when the file holds xyz alone). channels: as read_image's (default
R,G,B[,A]).)");

  m.def("write_image", &write_image_file, py::arg("path"), py::arg("pixels"),
        py::arg("like") = py::none(), py::kw_only(), py::arg("channels") = std::nullopt,
        py::arg("colorspace") = std::nullopt, py::arg("metadata") = std::nullopt,
        py::arg("type") = "float", py::arg("compression") = "", py::arg("tile_size") = 0,
        R"(Writes an array (height, width, channels) as an image file: to a temporary in the
same folder, renamed when complete.

like: an ImageFile whose windows, channel names, colour space and metadata the file takes
(the pixels must have its data window's size). channels: names (default like's, else Y, Y,A,
R,G,B or R,G,B,A by count). colorspace: the colour space to declare (no pixel is
converted). metadata: attributes to add or replace. type: uint8, uint16, half or float (the
stored type). compression: e.g. "zip", "piz", "dwaa:45" ("" the format's default).
tile_size: square tiles (0: scanlines).)");

  m.def(
      "write_vector_image",
      [](const fs::path& path, const py::handle& pixels, const PyImageFile* like) {
        require_exr_output(path, "normal and difference maps");
        const InputImage in = input_vector_image(pixels, "pixels");
        ImageHeader header;
        if (like) {
          header = like->header;
          const Rect& dw = header.data_window;
          if (dw.width() != in.view.bounds().width() || dw.height() != in.view.bounds().height())
            throw_bad_input(fmt::format("write_vector_image: the pixels are {}×{}, {} holds {}×{}",
                                        in.view.bounds().width(), in.view.bounds().height(),
                                        like->path.string(), dw.width(), dw.height()));
        } else {
          header.data_window = header.display_window = in.view.bounds();
        }
        py::gil_scoped_release release;
        AtomicOutput out(path, {});
        write_vector_image(out, placed(in.view, header.data_window), header, {});
      },
      py::arg("path"), py::arg("pixels"), py::arg("like") = py::none(),
      R"(Writes a normal or difference map as the CLI does: float EXR, channels R,G,B,A
(xyz, validity), the data colour space; windows and metadata from like when given.)");
}

}  // namespace crease::python
