// lcm-spy with a receive buffer that holds a whole SLAM_MAP (`./mbot spy`, tests/SpyShot.java).
// lcm-spy's Java LCM reads its multicast socket with the kernel's default buffer
// (net.core.rmem_default, 208 KiB on Debian) and ignores the URL's recv_buf_size. The
// simulator's map (24 m at 2.5 cm) is a 0.77 MB message, sent as a burst of 64 KB fragments; on a
// busy machine the reader falls behind and the kernel drops a fragment of every map, so SLAM_MAP
// never shows up. This starts lcm-spy as usual (same arguments), then enlarges the buffer of every
// LCM socket it opened to 4 MiB (the kernel caps it at net.core.rmem_max).
// usage: java -cp lcm.jar:jchart2d.jar:mbot_lcmtypes.jar scripts/LcmSpy.java [lcm-spy's ARGS]
import java.lang.reflect.Field;
import java.net.DatagramSocket;

public class LcmSpy {
  static final int BUFFER_BYTES = 4 << 20;

  /** Enlarges every running LCM UDP reader's socket buffer; returns how many it found. */
  public static int enlargeReceiveBuffers(int bytes) {
    int n = 0;
    for (Thread t : Thread.getAllStackTraces().keySet()) {
      if (!t.getClass().getName().equals("lcm.lcm.UDPMulticastProvider$ReaderThread")) continue;
      try {
        Field outer = t.getClass().getDeclaredField("this$0");
        outer.setAccessible(true);
        Object provider = outer.get(t);
        Field sock = provider.getClass().getDeclaredField("sock");
        sock.setAccessible(true);
        DatagramSocket s = (DatagramSocket) sock.get(provider);
        s.setReceiveBufferSize(bytes);
        System.err.println("lcm-spy: receive buffer " + s.getReceiveBufferSize() + " bytes (asked "
            + bytes + "; the kernel caps it at net.core.rmem_max)");
        ++n;
      } catch (ReflectiveOperationException | java.io.IOException e) {
        System.err.println("lcm-spy: could not enlarge the receive buffer: " + e);
      }
    }
    return n;
  }

  /** lcm-spy's main, then the larger buffers. */
  public static void start(String[] args) {
    lcm.spy.Spy.main(args);
    if (enlargeReceiveBuffers(BUFFER_BYTES) == 0)
      System.err.println("lcm-spy: no LCM UDP socket found; its buffer is the kernel's default");
  }

  public static void main(String[] args) {
    start(args);
  }
}
