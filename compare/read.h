// Reading the two images of a comparison from files.
#pragma once

#include <string>

#include "src/image/frame.h"

namespace shadediff::compare {

struct ImageFile {
    Frame frame;            // as readFrame gives it: linear RGBA (+ AOVs when the file has them)
    bool hasAlpha = false;  // the file has an alpha channel (else readFrame set alpha to 1)
    // The file's colour is floating point (EXR, float TIFF): linear, of any
    // range (FLIP reads it as HDR); else integer, decoded by readFrame.
    bool floatColour = false;
};

// readFrame(path), whether the file has alpha and float colour. Throws Error(BadInput)
// "compare: cannot read PATH: reason".
ImageFile readImageFile(const std::string& path);

// The channels to compare for two files, as idiff compares what the files
// hold: 4 (RGBA) when either has alpha, else 3 (RGB).
inline int comparedChannels(const ImageFile& ref, const ImageFile& test) {
    return ref.hasAlpha || test.hasAlpha ? 4 : 3;
}

}  // namespace shadediff::compare
