// shadediff::report — video files from 8-bit pictures, and back, through
// FFmpeg's libraries (Debian's libavcodec, libavformat, libswscale):
// - mp4: H.264 (libx264, High profile, CRF 18) in MP4, yuv420p, BT.709
//   limited range: what every browser plays. libx264 is GPL (LICENSE says
//   what that means for a build that links it).
// - webm: VP9 (libvpx, CRF 31) in WebM, yuv420p: the royalty-free choice.
// - gif: GIF (FFmpeg's encoder) from 3-3-2 RGB with error diffusion.
// yuv420p needs even sizes: an odd width or height is padded by one column
// or row repeating the edge. The file is encoded in memory and written with
// writeOutput (src/files.h): never half a file.
#pragma once

#include <memory>
#include <string>

#include "compare/images.h"

namespace shadediff::report {

enum class VideoFormat { Mp4, Webm, Gif };
const char* toString(VideoFormat f);  // "mp4", "webm", "gif": also the file extension
inline constexpr VideoFormat kVideoFormats[] = {VideoFormat::Mp4, VideoFormat::Webm,
                                                VideoFormat::Gif};

struct VideoOptions {
    VideoFormat format = VideoFormat::Mp4;
    int fps = 24;  // frames per second, 1 to 120
};

// Encodes pictures one at a time, all of one size, then writes the file.
class VideoWriter {
public:
    // Throws Error(Usage) for fps out of range or a size under 1 pixel,
    // Error(RenderFailure) when FFmpeg has no encoder for the format.
    VideoWriter(const std::string& path, int width, int height, const VideoOptions& options);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // Throws Error(BadInput) for a picture of another size,
    // Error(RenderFailure) when the encoder fails.
    void add(const compare::RgbImage& picture);
    // Flushes the encoder and writes the file; throws as writeOutput does.
    void finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// A PNG file as 8-bit RGB (FFmpeg's PNG decoder): what `animate encode`
// reads its frames with. Throws Error(BadInput) "PATH: not a PNG ...".
compare::RgbImage readPng(const std::string& path);

// What a video file holds, every frame decoded (FFmpeg's demuxers and
// decoders): for checks and `animate encode`'s summary.
struct VideoInfo {
    std::string container;    // the demuxer's name, e.g. "mov,mp4,m4a,3gp,3g2,mj2"
    std::string codec;        // e.g. "h264", "vp9", "gif"
    std::string pixelFormat;  // e.g. "yuv420p"
    int width = 0, height = 0;
    int frames = 0;  // frames decoded
    double fps = 0;  // the stream's average frame rate
};
// Throws Error(BadInput) "PATH: what" when it cannot be read or decoded.
VideoInfo probeVideo(const std::string& path);

}  // namespace shadediff::report
