// USB discovery and OpenNI2 without hardware: the vendor/product table, and that enumerating an
// empty bus (this machine has no USB devices and no /dev/bus/usb) and opening a missing OpenNI2
// device give clear answers rather than crashes. Streaming from real sensors is not tested here.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "engine/capture/openni_source.h"
#include "engine/capture/source.h"
#include "engine/capture/usb_discovery.h"

namespace headon::capture {
namespace {

TEST(CaptureDiscovery, KnowsTheRgbdSensorIds) {
    auto kinect = classify_usb(0x045e, 0x02ae);
    ASSERT_TRUE(kinect);
    EXPECT_EQ(kinect->handler, "kinect:N");
    EXPECT_TRUE(classify_usb(0x045e, 0x02b0));          // its motor: listed, no source
    EXPECT_EQ(classify_usb(0x045e, 0x02b0)->handler, "");
    EXPECT_EQ(classify_usb(0x1d27, 0x0600)->handler, "openni:N");
    EXPECT_EQ(classify_usb(0x1d27, 0x0601)->handler, "openni:N");
    EXPECT_TRUE(classify_usb(0x2bc5, 0x0401));
    EXPECT_TRUE(classify_usb(0x8086, 0x0b07));
    EXPECT_FALSE(classify_usb(0x1d27, 0x0602));
    EXPECT_FALSE(classify_usb(0x045e, 0x0745));          // a Microsoft mouse
    EXPECT_FALSE(classify_usb(0x046d, 0x0825));          // a Logitech webcam is a V4L2 device, not USB-listed here
}

TEST(CaptureDiscovery, ListingTheBusAnswersEitherWay) {
    auto sensors = list_usb_sensors();
    if (sensors) {
        for (const UsbSensor& s : *sensors) EXPECT_TRUE(classify_usb(s.vendor, s.product)) << s.sensor.name;
    } else {
        EXPECT_NE(sensors.error().reason.find("libusb"), std::string::npos) << sensors.error().reason;
    }
}

TEST(CaptureDiscovery, HotplugWatcherStartsAndStopsCleanly) {
    std::atomic<int> arrivals{0};
    auto watcher = UsbWatcher::start([&](const UsbSensor&, bool arrived) { arrivals += arrived ? 1 : 0; });
    if (!watcher) {
        // Refusing must still be a clear libusb answer; there is then nothing to start or stop.
        ASSERT_NE(watcher.error().reason.find("libusb"), std::string::npos) << watcher.error().reason;
        GTEST_SKIP() << "no USB hotplug here, so nothing to start and stop: " << watcher.error().reason;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    watcher->reset();
    // LIBUSB_HOTPLUG_ENUMERATE reports the sensors attached at start as arrivals.
    auto sensors = list_usb_sensors();
    if (!sensors) GTEST_SKIP() << "the watcher started but the bus cannot be listed to count arrivals: " << sensors.error().reason;
    EXPECT_EQ(arrivals.load(), int(sensors->size()));
}

TEST(CaptureDiscovery, OpenniWithoutADeviceSaysSo) {
    auto devices = enumerate_openni();
    ASSERT_TRUE(devices) << devices.error().reason;  // Debian's OpenNI2 initialises without hardware
    if (!devices->empty()) GTEST_SKIP() << "an OpenNI2 device is attached; this test is about having none";
    auto source = open_source("openni:0");
    ASSERT_FALSE(source);
    EXPECT_NE(source.error().reason.find("openni:0: no OpenNI2 device 0 (OpenNI2 enumerates 0 device(s)"), std::string::npos)
        << source.error().reason;
}

TEST(CaptureDiscovery, KinectWithoutADeviceSaysSo) {
    // Against the real libfreenect (not fakenect): there is no USB bus here.
    if (std::getenv("FAKENECT_PATH")) GTEST_SKIP() << "FAKENECT_PATH is set: fakenect always reports one device";
    auto source = open_source("kinect:0");
    ASSERT_FALSE(source);
    EXPECT_NE(source.error().reason.find("kinect:0: "), std::string::npos) << source.error().reason;
}

}  // namespace
}  // namespace headon::capture
