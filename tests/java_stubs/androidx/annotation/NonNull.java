// Signature stub written for basebot-plan's compile test from the public API of AndroidX Annotation
// 1.x (androidx.annotation:annotation; developer.android.com/reference/androidx/annotation/NonNull).
package androidx.annotation;

import java.lang.annotation.ElementType;
import java.lang.annotation.Retention;
import java.lang.annotation.RetentionPolicy;
import java.lang.annotation.Target;

@Retention(RetentionPolicy.CLASS)
@Target({ElementType.METHOD, ElementType.PARAMETER, ElementType.FIELD, ElementType.LOCAL_VARIABLE})
public @interface NonNull {
}
