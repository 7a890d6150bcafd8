#include "exr_channels.hpp"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <vector>
#include <openexr.h>

namespace pc {

namespace {
void quiet(exr_const_context_t, exr_result_t, const char *) {}
}

cv::Mat read_exr_channel(const std::string &path, const std::string &name, std::string &why)
{
    exr_context_t ctx = nullptr;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet;
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS) {
        why = "cannot be read as OpenEXR";
        return {};
    }
    cv::Mat out;
    exr_attr_box2i_t dw;
    int lines = 0;
    exr_storage_t storage;
    if (exr_get_storage(ctx, 0, &storage) != EXR_ERR_SUCCESS || storage != EXR_STORAGE_SCANLINE ||
        exr_get_data_window(ctx, 0, &dw) != EXR_ERR_SUCCESS ||
        exr_get_scanlines_per_chunk(ctx, 0, &lines) != EXR_ERR_SUCCESS) {
        why = "is not a scanline OpenEXR image";
        exr_finish(&ctx);
        return {};
    }
    int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1 || w > 65536 || h > 65536) {
        why = "has an unusable data window";
        exr_finish(&ctx);
        return {};
    }
    out = cv::Mat(h, w, CV_32F, cv::Scalar(0));
    // Every channel is decoded, the others into scratch rows: OpenEXR 3.1's
    // fast unpackers (e.g. three interleaved half channels) write through
    // a skipped channel's NULL pointer.
    std::vector<cv::Mat> scratch;
    exr_decode_pipeline_t dec;
    std::memset(&dec, 0, sizeof dec);
    bool first = true, found = false, ok = true;
    for (int y = dw.min.y; y <= dw.max.y && ok; y += lines) {
        exr_chunk_info_t ci;
        if (exr_read_scanline_chunk_info(ctx, 0, y, &ci) != EXR_ERR_SUCCESS) {
            ok = false;
            break;
        }
        exr_result_t rv = first ? exr_decoding_initialize(ctx, 0, &ci, &dec)
                                : exr_decoding_update(ctx, 0, &ci, &dec);
        if (rv != EXR_ERR_SUCCESS) {
            ok = false;
            break;
        }
        for (int c = 0; c < dec.channel_count; c++) {
            exr_coding_channel_info_t &ch = dec.channels[c];
            if (name == ch.channel_name && ch.height > 0) {
                found = true;
                ch.decode_to_ptr = reinterpret_cast<uint8_t *>(out.ptr<float>(ci.start_y - dw.min.y));
                ch.user_pixel_stride = sizeof(float);
                ch.user_line_stride = (int32_t)(sizeof(float) * w);
                ch.user_bytes_per_element = sizeof(float);
                ch.user_data_type = EXR_PIXEL_FLOAT;
            } else {
                if ((int)scratch.size() <= c)
                    scratch.resize(c + 1);
                if (scratch[c].empty())
                    scratch[c] = cv::Mat(std::max(1, lines), w, CV_32F);
                ch.decode_to_ptr = reinterpret_cast<uint8_t *>(scratch[c].ptr<float>(0));
                ch.user_pixel_stride = sizeof(float);
                ch.user_line_stride = (int32_t)(sizeof(float) * w);
                ch.user_bytes_per_element = sizeof(float);
                ch.user_data_type = EXR_PIXEL_FLOAT;
            }
        }
        if (!found) {
            why = "has no channel '" + name + "'";
            exr_decoding_destroy(ctx, &dec);
            exr_finish(&ctx);
            return {};
        }
        if (first)
            rv = exr_decoding_choose_default_routines(ctx, 0, &dec);
        if (rv == EXR_ERR_SUCCESS)
            rv = exr_decoding_run(ctx, 0, &dec);
        ok = rv == EXR_ERR_SUCCESS;
        first = false;
    }
    if (!first)
        exr_decoding_destroy(ctx, &dec);
    exr_finish(&ctx);
    if (!ok) {
        why = "is truncated or corrupt";
        return {};
    }
    return out;
}

double read_exr_double_attr(const std::string &path, const std::string &name)
{
    exr_context_t ctx = nullptr;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet;
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS)
        return NAN;
    const exr_attribute_t *a = nullptr;
    double v = NAN;
    if (exr_get_attribute_by_name(ctx, 0, name.c_str(), &a) == EXR_ERR_SUCCESS && a) {
        if (a->type == EXR_ATTR_DOUBLE)
            v = a->d;
        else if (a->type == EXR_ATTR_FLOAT)
            v = a->f;
    }
    exr_finish(&ctx);
    return v;
}

} // namespace pc
