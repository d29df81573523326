// What lcm-spy sees with our jar on its class path (./mbot spy): lcm-spy's own type database
// (lcm.spy.LCMTypeDatabase, which scans the class path as lcm-spy does) must find every one of our
// types by its fingerprint and decode it, and decode every event of the given logs.
// usage: java -cp lcm.jar:mbot_lcmtypes.jar tests/SpyDecode.java TYPES_JAR LOG...
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.ByteBuffer;
import java.util.Enumeration;
import java.util.TreeMap;
import java.util.jar.JarEntry;
import java.util.jar.JarFile;
import lcm.lcm.LCMEncodable;
import lcm.logging.Log;
import lcm.spy.LCMTypeDatabase;

public class SpyDecode {
  /** Strings "" and nested messages made, so that a default message encodes. */
  static void fill(Object o) throws Exception {
    for (Field f : o.getClass().getFields()) {
      if (Modifier.isStatic(f.getModifiers())) continue;
      Class<?> t = f.getType();
      if (t == String.class) {
        f.set(o, "");
      } else if (LCMEncodable.class.isAssignableFrom(t)) {
        Object n = t.getConstructor().newInstance();
        fill(n);
        f.set(o, n);
      } else if (t.isArray() && LCMEncodable.class.isAssignableFrom(t.getComponentType())) {
        Object[] a = (Object[]) f.get(o);
        if (a == null) {
          f.set(o, java.lang.reflect.Array.newInstance(t.getComponentType(), 0));
        } else {
          for (int i = 0; i < a.length; ++i) {
            a[i] = t.getComponentType().getConstructor().newInstance();
            fill(a[i]);
          }
        }
      } else if (t.isArray() && f.get(o) == null) {
        f.set(o, java.lang.reflect.Array.newInstance(t.getComponentType(), 0));
      }
    }
  }

  static Object decode(LCMTypeDatabase db, byte[] data) throws Exception {
    if (data.length < 8) return null;
    long fp = ByteBuffer.wrap(data, 0, 8).getLong();
    Class<?> c = db.getClassByFingerprint(fp);
    if (c == null) return null;
    return c.getConstructor(byte[].class).newInstance((Object) data);
  }

  public static void main(String[] args) throws Exception {
    LCMTypeDatabase db = new LCMTypeDatabase();
    int types = 0, bad = 0;
    try (JarFile jar = new JarFile(args[0])) {
      for (Enumeration<JarEntry> e = jar.entries(); e.hasMoreElements();) {
        String name = e.nextElement().getName();
        if (!name.startsWith("mbot_lcm_msgs/") || !name.endsWith(".class") || name.contains("$")) continue;
        Class<?> c = Class.forName(name.replace('/', '.').replace(".class", ""));
        LCMEncodable m = (LCMEncodable) c.getConstructor().newInstance();
        fill(m);
        ByteArrayOutputStream bytes = new ByteArrayOutputStream();
        m.encode(new DataOutputStream(bytes));
        Object back = decode(db, bytes.toByteArray());
        if (back == null) {
          System.out.println("SpyDecode: lcm-spy does not find " + c.getName());
          ++bad;
        }
        ++types;
      }
    }
    System.out.println("SpyDecode: lcm-spy's type database finds and decodes " + (types - bad) + " of "
        + types + " types");
    for (int i = 1; i < args.length; ++i) {
      TreeMap<String, int[]> per = new TreeMap<>();  // channel -> decoded, not
      Log log = new Log(args[i], "r");
      try {
        for (;;) {
          Log.Event ev = log.readNext();
          int[] n = per.computeIfAbsent(ev.channel, k -> new int[2]);
          if (decode(db, ev.data) != null) ++n[0]; else ++n[1];
        }
      } catch (java.io.EOFException end) {
        // the end of the log
      }
      StringBuilder s = new StringBuilder();
      for (var e : per.entrySet()) {
        s.append(' ').append(e.getKey()).append(' ').append(e.getValue()[0]);
        // LCM_SELF_TEST, LCM_TUNNEL_INTROSPECT: lcm's own, not ours
        if (e.getValue()[1] > 0 && !e.getKey().startsWith("LCM_")) {
          s.append(" (").append(e.getValue()[1]).append(" NOT DECODED)");
          ++bad;
        }
      }
      System.out.println("SpyDecode: " + args[i] + ":" + s);
    }
    System.exit(bad == 0 ? 0 : 1);
  }
}
