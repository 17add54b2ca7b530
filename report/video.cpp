#include "report/video.h"

#include <algorithm>
#include <cstring>
#include <string_view>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::report {
namespace {

std::string avError(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

// FFmpeg's own messages: none (x264 and libvpx report their setup at
// "info"); ours carry the reason.
void quietLibraries() {
    static const bool once = [] {
        av_log_set_level(AV_LOG_QUIET);
        return true;
    }();
    (void)once;
}

struct Encoding {
    const char* muxer;
    const char* encoder;
    AVPixelFormat pixelFormat;
};
Encoding encodingOf(VideoFormat f) {
    switch (f) {
        case VideoFormat::Webm:
            return {"webm", "libvpx-vp9", AV_PIX_FMT_YUV420P};
        case VideoFormat::Gif:
            return {"gif", "gif", AV_PIX_FMT_RGB8};
        case VideoFormat::Mp4:
            break;
    }
    return {"mp4", "libx264", AV_PIX_FMT_YUV420P};
}

// The muxer writes here: a growing buffer it may seek in (MP4 patches its
// header at the end).
struct MemoryOutput {
    std::string bytes;
    std::size_t at = 0;
    static int write(void* opaque, std::uint8_t* data, int size) {  // FFmpeg 5: not const
        auto* m = static_cast<MemoryOutput*>(opaque);
        if (m->at + std::size_t(size) > m->bytes.size()) m->bytes.resize(m->at + std::size_t(size));
        std::memcpy(&m->bytes[m->at], data, std::size_t(size));
        m->at += std::size_t(size);
        return size;
    }
    static std::int64_t seek(void* opaque, std::int64_t offset, int whence) {
        auto* m = static_cast<MemoryOutput*>(opaque);
        whence &= ~AVSEEK_FORCE;
        if (whence == AVSEEK_SIZE) return std::int64_t(m->bytes.size());
        const std::int64_t base = whence == SEEK_CUR   ? std::int64_t(m->at)
                                  : whence == SEEK_END ? std::int64_t(m->bytes.size())
                                                       : 0;
        if (base + offset < 0) return AVERROR(EINVAL);
        m->at = std::size_t(base + offset);
        return std::int64_t(m->at);
    }
};

struct FrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct CodecDeleter {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct ScaleDeleter {
    void operator()(SwsContext* s) const { sws_freeContext(s); }
};
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using CodecPtr = std::unique_ptr<AVCodecContext, CodecDeleter>;
using ScalePtr = std::unique_ptr<SwsContext, ScaleDeleter>;

FramePtr allocFrame() {
    FramePtr f(av_frame_alloc());
    if (!f) throw Error(ExitCode::RenderFailure, "video: out of memory");
    return f;
}
PacketPtr allocPacket() {
    PacketPtr p(av_packet_alloc());
    if (!p) throw Error(ExitCode::RenderFailure, "video: out of memory");
    return p;
}

}  // namespace

const char* toString(VideoFormat f) { return encodingOf(f).muxer; }

struct VideoWriter::Impl {
    std::string path;
    VideoOptions options;
    int width = 0, height = 0;            // the pictures'
    int codedWidth = 0, codedHeight = 0;  // the stream's: even for yuv420p
    MemoryOutput output;
    AVFormatContext* format = nullptr;
    AVIOContext* io = nullptr;
    CodecPtr codec;
    AVStream* stream = nullptr;
    ScalePtr scale;
    FramePtr frame;
    PacketPtr packet;
    std::vector<std::uint8_t> padded;  // RGB24, coded size
    std::int64_t next = 0;             // pts of the next picture, in 1/fps
    bool finished = false;

    void fail(const std::string& what, int code) {
        throw Error(ExitCode::RenderFailure,
                    "video " + path + ": " + what + (code ? ": " + avError(code) : ""));
    }
    // Sends `f` (nullptr: flush) and writes every packet that comes out.
    void encode(const AVFrame* f) {
        int ret = avcodec_send_frame(codec.get(), f);
        if (ret < 0) fail("encoding a frame", ret);
        for (;;) {
            ret = avcodec_receive_packet(codec.get(), packet.get());
            if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
            if (ret < 0) fail("encoding a frame", ret);
            av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
            packet->stream_index = stream->index;
            ret = av_interleaved_write_frame(format, packet.get());
            if (ret < 0) fail("writing a packet", ret);
        }
    }
    ~Impl() {
        if (io) {
            av_freep(&io->buffer);
            avio_context_free(&io);
        }
        if (format) avformat_free_context(format);
    }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height,
                         const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
    quietLibraries();
    Impl& m = *impl_;
    m.path = path;
    m.options = options;
    if (options.fps < 1 || options.fps > 120)
        throw Error(ExitCode::Usage, "video: --fps " + std::to_string(options.fps) +
                                         ": expected 1 to 120 frames per second");
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw Error(ExitCode::Usage, "video: a picture of " + std::to_string(width) + "x" +
                                         std::to_string(height) + " cannot be encoded");
    resolveOutput(path, OutputKind::Binary);  // a bad path fails before the work
    const Encoding e = encodingOf(options.format);
    m.width = width;
    m.height = height;
    const bool chroma = e.pixelFormat == AV_PIX_FMT_YUV420P;
    m.codedWidth = chroma ? (width + 1) / 2 * 2 : width;
    m.codedHeight = chroma ? (height + 1) / 2 * 2 : height;

    const AVCodec* encoder = avcodec_find_encoder_by_name(e.encoder);
    if (!encoder)
        throw Error(ExitCode::RenderFailure, std::string("video: this FFmpeg has no ") + e.encoder +
                                                 " encoder (for " + e.muxer + ")");
    int ret = avformat_alloc_output_context2(&m.format, nullptr, e.muxer, nullptr);
    if (ret < 0 || !m.format) m.fail(std::string("no ") + e.muxer + " muxer", ret);
    m.stream = avformat_new_stream(m.format, nullptr);
    if (!m.stream) m.fail("cannot add a stream", 0);
    m.codec.reset(avcodec_alloc_context3(encoder));
    if (!m.codec) m.fail("cannot allocate the encoder", 0);
    AVCodecContext& c = *m.codec;
    c.width = m.codedWidth;
    c.height = m.codedHeight;
    c.pix_fmt = e.pixelFormat;
    c.time_base = AVRational{1, options.fps};
    c.framerate = AVRational{options.fps, 1};
    c.gop_size = options.fps * 2;
    c.sample_aspect_ratio = AVRational{1, 1};
    c.thread_count = 1;  // one thread: the same bytes on every machine
    if (chroma) {
        c.colorspace = AVCOL_SPC_BT709;
        c.color_primaries = AVCOL_PRI_BT709;
        c.color_trc = AVCOL_TRC_IEC61966_2_1;  // the pictures are sRGB-encoded
        c.color_range = AVCOL_RANGE_MPEG;
    }
    if (m.format->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (options.format == VideoFormat::Mp4) {
        av_dict_set(&opts, "crf", "18", 0);
        av_dict_set(&opts, "preset", "medium", 0);
        av_dict_set(&opts, "profile", "high", 0);
    } else if (options.format == VideoFormat::Webm) {
        c.bit_rate = 0;  // constant quality
        av_dict_set(&opts, "crf", "31", 0);
        av_dict_set(&opts, "deadline", "good", 0);
        av_dict_set(&opts, "cpu-used", "4", 0);
    }
    ret = avcodec_open2(&c, encoder, &opts);
    av_dict_free(&opts);
    if (ret < 0) m.fail(std::string("cannot open the ") + e.encoder + " encoder", ret);
    ret = avcodec_parameters_from_context(m.stream->codecpar, &c);
    if (ret < 0) m.fail("stream parameters", ret);
    m.stream->time_base = c.time_base;
    m.stream->avg_frame_rate = c.framerate;

    constexpr int kBuffer = 1 << 16;
    auto* buffer = static_cast<unsigned char*>(av_malloc(kBuffer));
    if (!buffer) m.fail("out of memory", 0);
    m.io = avio_alloc_context(buffer, kBuffer, 1, &m.output, nullptr, &MemoryOutput::write,
                              &MemoryOutput::seek);
    if (!m.io) {
        av_free(buffer);
        m.fail("out of memory", 0);
    }
    m.io->seekable = AVIO_SEEKABLE_NORMAL;
    m.format->pb = m.io;
    m.format->flags |= AVFMT_FLAG_CUSTOM_IO | AVFMT_FLAG_BITEXACT;
    ret = avformat_write_header(m.format, nullptr);
    if (ret < 0) m.fail("writing the header", ret);

    // RGB24 (sRGB bytes, full range) to the coded format; error diffusion
    // for GIF's 256 colours.
    const int flags =
        SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT | (chroma ? 0 : SWS_ERROR_DIFFUSION);
    m.scale.reset(sws_getContext(m.codedWidth, m.codedHeight, AV_PIX_FMT_RGB24, m.codedWidth,
                                 m.codedHeight, e.pixelFormat, flags, nullptr, nullptr, nullptr));
    if (!m.scale) m.fail("no conversion from RGB to the encoder's format", 0);
    if (chroma)
        sws_setColorspaceDetails(m.scale.get(), sws_getCoefficients(SWS_CS_ITU709), 1,
                                 sws_getCoefficients(SWS_CS_ITU709), 0, 0, 1 << 16, 1 << 16);
    m.frame = allocFrame();
    m.frame->format = e.pixelFormat;
    m.frame->width = m.codedWidth;
    m.frame->height = m.codedHeight;
    ret = av_frame_get_buffer(m.frame.get(), 0);
    if (ret < 0) m.fail("allocating a frame", ret);
    m.packet = allocPacket();
    m.padded.resize(std::size_t(m.codedWidth) * m.codedHeight * 3);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::add(const compare::RgbImage& picture) {
    Impl& m = *impl_;
    if (picture.width != m.width || picture.height != m.height)
        throw Error(ExitCode::BadInput,
                    "video " + m.path + ": a picture of " + std::to_string(picture.width) + "x" +
                        std::to_string(picture.height) + " among pictures of " +
                        std::to_string(m.width) + "x" + std::to_string(m.height));
    // The picture, its last column and row repeated to the coded size.
    const std::size_t row = std::size_t(m.width) * 3, codedRow = std::size_t(m.codedWidth) * 3;
    for (int y = 0; y < m.codedHeight; ++y) {
        const std::uint8_t* src = &picture.pixels[std::size_t(std::min(y, m.height - 1)) * row];
        std::uint8_t* dst = &m.padded[std::size_t(y) * codedRow];
        std::copy_n(src, row, dst);
        for (int x = m.width; x < m.codedWidth; ++x) std::copy_n(src + row - 3, 3, dst + x * 3);
    }
    int ret = av_frame_make_writable(m.frame.get());
    if (ret < 0) m.fail("allocating a frame", ret);
    const std::uint8_t* src[1] = {m.padded.data()};
    const int stride[1] = {int(codedRow)};
    sws_scale(m.scale.get(), src, stride, 0, m.codedHeight, m.frame->data, m.frame->linesize);
    m.frame->pts = m.next++;
    m.encode(m.frame.get());
}

void VideoWriter::finish() {
    Impl& m = *impl_;
    if (m.finished) return;
    m.finished = true;
    m.encode(nullptr);
    const int ret = av_write_trailer(m.format);
    if (ret < 0) m.fail("writing the trailer", ret);
    avio_flush(m.io);
    writeOutput(m.path, m.output.bytes, OutputKind::Binary);
}

namespace {

struct InputDeleter {
    void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};

// Decodes every frame `packet` gives (nullptr: flush), calling `each`.
template <typename F>
void decodePacket(AVCodecContext* codec, const AVPacket* packet, AVFrame* frame,
                  const std::string& path, F&& each) {
    int ret = avcodec_send_packet(codec, packet);
    if (ret < 0 && ret != AVERROR_EOF)
        throw Error(ExitCode::BadInput, path + ": cannot decode: " + avError(ret));
    for (;;) {
        ret = avcodec_receive_frame(codec, frame);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
        if (ret < 0) throw Error(ExitCode::BadInput, path + ": cannot decode: " + avError(ret));
        each(*frame);
        av_frame_unref(frame);
    }
}

}  // namespace

compare::RgbImage readPng(const std::string& path) {
    quietLibraries();
    const std::string bytes = readFile(path);
    if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
        throw Error(ExitCode::BadInput, path + ": not a PNG file");
    const AVCodec* decoder = avcodec_find_decoder(AV_CODEC_ID_PNG);
    if (!decoder) throw Error(ExitCode::RenderFailure, "this FFmpeg has no PNG decoder");
    CodecPtr codec(avcodec_alloc_context3(decoder));
    if (!codec || avcodec_open2(codec.get(), decoder, nullptr) < 0)
        throw Error(ExitCode::RenderFailure, "cannot open FFmpeg's PNG decoder");
    PacketPtr packet = allocPacket();
    if (av_new_packet(packet.get(), int(bytes.size())) < 0)
        throw Error(ExitCode::RenderFailure, "video: out of memory");
    std::memcpy(packet->data, bytes.data(), bytes.size());
    FramePtr frame = allocFrame();
    compare::RgbImage image;
    auto take = [&](const AVFrame& f) {
        if (image.width) return;
        ScalePtr scale(sws_getContext(f.width, f.height, AVPixelFormat(f.format), f.width, f.height,
                                      AV_PIX_FMT_RGB24, SWS_POINT, nullptr, nullptr, nullptr));
        if (!scale) throw Error(ExitCode::BadInput, path + ": a PNG of an unusual pixel format");
        image.width = f.width;
        image.height = f.height;
        image.pixels.resize(std::size_t(f.width) * f.height * 3);
        std::uint8_t* dst[1] = {image.pixels.data()};
        const int stride[1] = {f.width * 3};
        sws_scale(scale.get(), f.data, f.linesize, 0, f.height, dst, stride);
    };
    decodePacket(codec.get(), packet.get(), frame.get(), path, take);
    decodePacket(codec.get(), nullptr, frame.get(), path, take);
    if (!image.width) throw Error(ExitCode::BadInput, path + ": not a PNG that decodes");
    return image;
}

VideoInfo probeVideo(const std::string& path) {
    quietLibraries();
    AVFormatContext* raw = nullptr;
    int ret = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (ret < 0) throw Error(ExitCode::BadInput, path + ": cannot open: " + avError(ret));
    std::unique_ptr<AVFormatContext, InputDeleter> input(raw);
    ret = avformat_find_stream_info(input.get(), nullptr);
    if (ret < 0) throw Error(ExitCode::BadInput, path + ": no stream info: " + avError(ret));
    const AVCodec* decoder = nullptr;
    const int index = av_find_best_stream(input.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
    if (index < 0 || !decoder) throw Error(ExitCode::BadInput, path + ": no video stream");
    const AVStream* stream = input->streams[index];
    CodecPtr codec(avcodec_alloc_context3(decoder));
    if (!codec || avcodec_parameters_to_context(codec.get(), stream->codecpar) < 0 ||
        avcodec_open2(codec.get(), decoder, nullptr) < 0)
        throw Error(ExitCode::BadInput, path + ": cannot open its decoder");
    VideoInfo info;
    info.container = input->iformat->name;
    info.codec = decoder->name;
    info.width = stream->codecpar->width;
    info.height = stream->codecpar->height;
    const char* pf = av_get_pix_fmt_name(AVPixelFormat(stream->codecpar->format));
    info.pixelFormat = pf ? pf : "";
    info.fps = av_q2d(stream->avg_frame_rate);
    PacketPtr packet = allocPacket();
    FramePtr frame = allocFrame();
    auto count = [&](const AVFrame&) { ++info.frames; };
    while ((ret = av_read_frame(input.get(), packet.get())) >= 0) {
        if (packet->stream_index == index)
            decodePacket(codec.get(), packet.get(), frame.get(), path, count);
        av_packet_unref(packet.get());
    }
    if (ret != AVERROR_EOF)
        throw Error(ExitCode::BadInput, path + ": cannot read: " + avError(ret));
    decodePacket(codec.get(), nullptr, frame.get(), path, count);
    return info;
}

}  // namespace shadediff::report
