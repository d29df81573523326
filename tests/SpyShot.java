// lcm-spy itself, as a person sees it (on a virtual display, xvfb-run): starts lcm.spy.Spy in
// this JVM with our jar on the class path, lets it listen for a while, then reads its channel
// table (every channel and the type lcm-spy decoded it as) and saves a screenshot.
// lcm-spy is started as `./mbot spy` starts it (scripts/LcmSpy.java, compiled onto the class path).
// usage: java -cp lcm.jar:jchart2d.jar:mbot_lcmtypes.jar:LCMSPY_CLASSES tests/SpyShot.java OUT.png
//        SECONDS CHANNEL...
// (it waits until every named channel is listed with a type, at most SECONDS)
// Exits 1 when a named channel is missing from the table or has no decoded type.
import java.awt.Component;
import java.awt.Container;
import java.awt.Rectangle;
import java.awt.Robot;
import java.awt.Toolkit;
import java.awt.Window;
import java.io.File;
import java.util.HashMap;
import java.util.Map;
import javax.imageio.ImageIO;
import javax.swing.JTable;
import javax.swing.SwingUtilities;

public class SpyShot {
  static JTable find(Component c) {
    if (c instanceof JTable) return (JTable) c;
    if (c instanceof Container)
      for (Component k : ((Container) c).getComponents()) {
        JTable t = find(k);
        if (t != null) return t;
      }
    return null;
  }

  static boolean decoded(String t) {
    return t != null && !t.isEmpty() && !t.contains("?") && !t.equals("null");
  }

  /** lcm-spy's channel table: channel -> the type it decoded the channel as. */
  static void read(Map<String, String> types, StringBuilder header) {
    for (Window w : Window.getWindows()) {
      JTable t = find(w);
      if (t == null) continue;
      int channel = -1, type = -1;
      for (int c = 0; c < t.getColumnCount(); ++c) {
        String name = t.getColumnName(c).toLowerCase();
        header.append(t.getColumnName(c)).append(" | ");
        if (name.contains("channel")) channel = c;
        if (name.contains("type")) type = c;
      }
      for (int r = 0; r < t.getRowCount() && channel >= 0 && type >= 0; ++r)
        types.put(String.valueOf(t.getValueAt(r, channel)), String.valueOf(t.getValueAt(r, type)));
    }
  }

  public static void main(String[] args) throws Exception {
    Thread spy = new Thread(() -> LcmSpy.start(new String[] {}));
    spy.setDaemon(true);
    spy.start();
    // until every named channel is in the table with a type, or SECONDS have passed
    final Map<String, String> types = new HashMap<>();
    final StringBuilder header = new StringBuilder();
    final long end = System.currentTimeMillis() + (long) (Double.parseDouble(args[1]) * 1000);
    while (true) {
      Thread.sleep(500);
      types.clear();
      header.setLength(0);
      SwingUtilities.invokeAndWait(() -> read(types, header));
      boolean all = true;
      for (int i = 2; i < args.length; ++i) all &= decoded(types.get(args[i]));
      if (all || System.currentTimeMillis() > end) break;
    }
    Rectangle screen = new Rectangle(Toolkit.getDefaultToolkit().getScreenSize());
    ImageIO.write(new Robot().createScreenCapture(screen), "png", new File(args[0]));
    System.out.println("SpyShot: lcm-spy's columns: " + header);
    int bad = 0;
    for (int i = 2; i < args.length; ++i) {
      String t = types.get(args[i]);
      boolean ok = decoded(t);
      System.out.println("SpyShot: " + args[i] + " -> " + (t == null ? "(not in the table)" : t));
      if (!ok) ++bad;
    }
    System.out.println("SpyShot: " + types.size() + " channels in lcm-spy's table, "
        + (args.length - 2 - bad) + " of " + (args.length - 2) + " checked ones decoded");
    System.exit(bad == 0 ? 0 : 1);
  }
}
