#include "snapshot.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace kinframe::snapshot {

namespace {

cv::Mat readImage(const std::string& path) {
    cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
    if (m.empty()) {
        throw std::runtime_error("cannot read image " + path);
    }
    return m;
}

// The SSIM map of one channel (per pixel).
cv::Mat ssimMap(const cv::Mat& a8, const cv::Mat& b8) {
    const double c1 = (0.01 * 255) * (0.01 * 255);
    const double c2 = (0.03 * 255) * (0.03 * 255);
    cv::Mat a, b;
    a8.convertTo(a, CV_64F);
    b8.convertTo(b, CV_64F);
    const cv::Size win(11, 11);
    cv::Mat muA, muB, aa, bb, ab;
    cv::GaussianBlur(a, muA, win, 1.5);
    cv::GaussianBlur(b, muB, win, 1.5);
    cv::GaussianBlur(a.mul(a), aa, win, 1.5);
    cv::GaussianBlur(b.mul(b), bb, win, 1.5);
    cv::GaussianBlur(a.mul(b), ab, win, 1.5);
    const cv::Mat muA2 = muA.mul(muA);
    const cv::Mat muB2 = muB.mul(muB);
    const cv::Mat muAB = muA.mul(muB);
    const cv::Mat sA = aa - muA2;
    const cv::Mat sB = bb - muB2;
    const cv::Mat sAB = ab - muAB;
    cv::Mat num = (2 * muAB + c1).mul(2 * sAB + c2);
    cv::Mat den = (muA2 + muB2 + c1).mul(sA + sB + c2);
    cv::Mat map;
    cv::divide(num, den, map);
    return map;
}

Comparison compareMats(const cv::Mat& a, const cv::Mat& b) {
    Comparison c;
    c.sameSize = a.size() == b.size() && a.type() == b.type();
    if (!c.sameSize) {
        return c;
    }
    std::vector<cv::Mat> ca, cb;
    cv::split(a, ca);
    cv::split(b, cb);
    cv::Mat mean = cv::Mat::zeros(a.size(), CV_64F);
    for (size_t i = 0; i < ca.size(); ++i) {
        mean += ssimMap(ca[i], cb[i]) / static_cast<double>(ca.size());
    }
    c.ssim = cv::mean(mean)[0];
    // The worst tile: a missing curve, band or table column is a small part of the picture
    // but most of the tiles it crosses.
    c.minTileSsim = 1.0;
    for (int y = 0; y < a.rows; y += kTileSize) {
        for (int x = 0; x < a.cols; x += kTileSize) {
            const cv::Rect tile(x, y, std::min(kTileSize, a.cols - x),
                                std::min(kTileSize, a.rows - y));
            const double t = cv::mean(mean(tile))[0];
            if (t < c.minTileSsim) {
                c.minTileSsim = t;
                c.worstTileX = x;
                c.worstTileY = y;
            }
        }
    }
    const double norm = cv::norm(a, b, cv::NORM_L2SQR);
    const double mse = norm / static_cast<double>(a.total() * a.channels());
    c.psnr = mse == 0.0 ? std::numeric_limits<double>::infinity()
                        : 10.0 * std::log10(255.0 * 255.0 / mse);
    return c;
}

} // namespace

bool passes(const Comparison& c) {
    return c.sameSize && c.ssim >= kSsimThreshold && c.minTileSsim >= kTileSsimThreshold;
}

Comparison compareFiles(const std::string& a, const std::string& b) {
    return compareMats(readImage(a), readImage(b));
}

Outcome checkSnapshot(const std::string& name, const std::string& actualPng,
                      const std::string& baselineDir, const std::string& tempDir) {
    namespace fs = std::filesystem;
    Outcome out;
    fs::create_directories(tempDir);
    const fs::path baseline = fs::path(baselineDir) / (name + ".png");
    const cv::Mat actual = readImage(actualPng);
    if (!fs::exists(baseline)) {
        const fs::path candidate = fs::path(tempDir) / (name + ".candidate.png");
        cv::imwrite(candidate.string(), actual);
        out.message = "no baseline " + baseline.string() + "; wrote candidate " +
                      candidate.string() + " (inspect it, then copy it to the baseline path)";
        return out;
    }
    const cv::Mat expected = readImage(baseline.string());
    const Comparison c = compareMats(actual, expected);
    std::ostringstream msg;
    if (!c.sameSize) {
        msg << name << ": size " << actual.cols << "x" << actual.rows << " differs from baseline "
            << expected.cols << "x" << expected.rows;
    } else {
        msg << name << ": SSIM " << c.ssim << " (threshold " << kSsimThreshold << "), worst "
            << kTileSize << "-pixel tile " << c.minTileSsim << " at (" << c.worstTileX << ", "
            << c.worstTileY << ") (threshold " << kTileSsimThreshold << "), PSNR " << c.psnr
            << " dB";
    }
    out.passed = passes(c);
    if (!out.passed) {
        const fs::path actualOut = fs::path(tempDir) / (name + ".actual.png");
        const fs::path diffOut = fs::path(tempDir) / (name + ".diff.png");
        cv::imwrite(actualOut.string(), actual);
        if (c.sameSize) {
            cv::Mat diff;
            cv::absdiff(actual, expected, diff);
            cv::Mat amplified;
            diff.convertTo(amplified, -1, 4.0);
            cv::imwrite(diffOut.string(), amplified);
        } else {
            cv::imwrite(diffOut.string(), actual);
        }
        msg << "; actual: " << actualOut.string() << "; diff: " << diffOut.string();
    }
    out.message = msg.str();
    return out;
}

} // namespace kinframe::snapshot
