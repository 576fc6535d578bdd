"""The robot's starting bilingual vocabulary, as pure data.

Every entry names one concept by a canonical English id (``concept``), says
what kind of word it is, and lists its English and Arabic surface forms. The
first English form is the display name (``"orange"`` for the fruit whose id is
``"orange_fruit"``). Arabic forms are written as people type them (with hamza
and taa marbuta); :mod:`teachbot.language.arabic` normalises both these forms
and the user's words the same way before comparing them.

Conventions
-----------
* ``concept`` ids are unique across :data:`SEED_VOCABULARY`, so a knowledge
  store may use them as keys. Where one English word names two concepts, the
  rarer one gets a suffixed id (``orange`` the colour, ``orange_fruit`` the
  fruit).
* ``parents`` are is-a parents by concept id. Object types hang under
  ``thing``; places under ``place`` through ``room`` and ``furniture``.
* ``properties`` are ``(name, value)`` pairs whose values are concept ids:
  ``("colour", "red")``, ``("shape", "circle")``, ``("used_for", "eating")``.
* Colours are those of seed 000, Table 1 (black, white, yellow, green, cyan,
  blue, magenta -- printed "Magnetic" there -- and red) plus orange. Shapes are
  the four of seed 000 (circle, square, rectangle, triangle); solid names
  (sphere, cube, cylinder, box) are listed as synonyms of the outline the
  camera sees. A word that is both an object type and a shape synonym
  ("cube", "box") is parsed as the type; the type's ``shape`` property keeps
  the link.
* Multi-word forms ("living room", "غرفة المعيشة", "look for") are allowed;
  the lexicon matches them as phrases.
"""

from __future__ import annotations

from dataclasses import dataclass

KINDS = (
    "colour",
    "shape",
    "type",
    "place",
    "verb",
    "size",
    "function",
    "question",
    "answer",
    "category",
)


@dataclass(frozen=True)
class VocabularyEntry:
    """One concept with its names in English and Arabic.

    Attributes
    ----------
    concept : str
        Canonical English id ("red", "ball", "kitchen", "find").
    kind : str
        One of :data:`KINDS`.
    en : tuple of str
        English forms; the first is the canonical display name.
    ar : tuple of str
        Arabic forms including gender and number forms ("أحمر", "حمراء", "حمر").
    parents : tuple of str
        Is-a parents by concept id.
    properties : tuple of (str, str)
        Property name and value (a concept id), e.g. ``("used_for", "eating")``.
    """

    concept: str
    kind: str
    en: tuple[str, ...]
    ar: tuple[str, ...]
    parents: tuple[str, ...] = ()
    properties: tuple[tuple[str, str], ...] = ()


_E = VocabularyEntry

_COLOURS = (
    _E("red", "colour", ("red", "reddish"), ("أحمر", "حمراء", "حمر", "الحمر")),
    _E("black", "colour", ("black",), ("أسود", "سوداء", "سود")),
    _E("white", "colour", ("white",), ("أبيض", "بيضاء", "بيض")),
    _E("yellow", "colour", ("yellow", "yellowish"), ("أصفر", "صفراء", "صفر")),
    _E("green", "colour", ("green", "greenish"), ("أخضر", "خضراء", "خضر")),
    _E("cyan", "colour", ("cyan", "turquoise", "sky blue"), ("سماوي", "سماوية", "تركواز")),
    _E("blue", "colour", ("blue", "bluish"), ("أزرق", "زرقاء", "زرق")),
    # Seed 000 Table 1 prints "Magnetic": the hue band 0.75-0.917 is magenta / purple.
    _E(
        "magenta",
        "colour",
        ("magenta", "purple", "violet", "pink"),
        ("أرجواني", "أرجوانية", "بنفسجي", "بنفسجية", "وردي", "وردية", "ماجنتا"),
    ),
    _E("orange", "colour", ("orange",), ("برتقالي", "برتقالية")),
)

_SHAPES = (
    _E(
        "circle",
        "shape",
        ("circle", "circles", "round", "circular", "sphere", "spheres", "spherical"),
        ("دائرة", "دوائر", "دائري", "دائرية", "مستدير", "مستديرة", "كروي", "كروية", "كرويه"),
    ),
    _E(
        "square",
        "shape",
        ("square", "squares", "cube", "cubes", "cubic"),
        ("مربع", "مربعة", "مربعات", "مكعب"),
    ),
    _E(
        "rectangle",
        "shape",
        (
            "rectangle",
            "rectangles",
            "rectangular",
            "oblong",
            "box",
            "cylinder",
            "cylinders",
            "cylindrical",
        ),
        ("مستطيل", "مستطيلة", "مستطيلات", "أسطوانة", "أسطواني", "أسطوانية", "صندوق"),
    ),
    _E(
        "triangle",
        "shape",
        ("triangle", "triangles", "triangular", "pyramid"),
        ("مثلث", "مثلثة", "مثلثات", "هرم"),
    ),
)

_CATEGORIES = (
    _E(
        "thing",
        "category",
        ("thing", "things", "object", "objects", "item", "items"),
        ("شيء", "أشياء", "جسم", "أجسام", "غرض", "أغراض"),
    ),
    _E("food", "category", ("food", "foods"), ("طعام", "أطعمة", "غذاء"), ("thing",)),
    _E("fruit", "category", ("fruit", "fruits"), ("فاكهة", "فواكه", "ثمرة", "ثمار"), ("food",)),
    _E(
        "toy",
        "category",
        ("toy", "toys"),
        ("لعبة", "ألعاب", "دمية"),
        ("thing",),
        (("used_for", "playing"),),
    ),
    _E(
        "container",
        "category",
        ("container", "containers"),
        ("وعاء", "أوعية", "حاوية"),
        ("thing",),
        (("used_for", "storing"),),
    ),
    _E(
        "place",
        "category",
        ("place", "places", "location", "spot"),
        ("مكان", "أماكن", "موقع", "موضع"),
    ),
    _E("room", "category", ("room", "rooms"), ("غرفة", "غرف", "حجرة"), ("place",)),
    _E("furniture", "category", ("furniture",), ("أثاث", "قطعة أثاث"), ("place",)),
)

_TYPES = (
    _E(
        "apple",
        "type",
        ("apple", "apples"),
        ("تفاحة", "تفاح", "تفاحات"),
        ("fruit",),
        (("colour", "red"), ("shape", "circle"), ("used_for", "eating")),
    ),
    _E(
        "banana",
        "type",
        ("banana", "bananas"),
        ("موزة", "موز", "موزات"),
        ("fruit",),
        (("colour", "yellow"), ("used_for", "eating")),
    ),
    _E(
        "orange_fruit",
        "type",
        ("orange", "oranges"),
        ("برتقالة", "برتقال", "برتقالات"),
        ("fruit",),
        (("colour", "orange"), ("shape", "circle"), ("used_for", "eating")),
    ),
    _E(
        "ball",
        "type",
        ("ball", "balls"),
        ("كرة", "كرات", "طابة"),
        ("toy",),
        (("shape", "circle"), ("used_for", "playing")),
    ),
    _E(
        "cube",
        "type",
        ("cube", "cubes", "dice"),
        ("مكعب", "مكعبات"),
        ("toy",),
        (("shape", "square"), ("used_for", "playing")),
    ),
    _E(
        "block",
        "type",
        ("block", "blocks", "brick", "bricks"),
        ("قالب", "قوالب", "لبنة"),
        ("toy",),
        (("shape", "rectangle"), ("used_for", "playing")),
    ),
    _E(
        "car",
        "type",
        ("car", "cars", "toy car"),
        ("سيارة", "سيارات"),
        ("toy",),
        (("used_for", "playing"),),
    ),
    _E(
        "cup",
        "type",
        ("cup", "cups", "mug", "mugs", "glass"),
        ("كوب", "أكواب", "فنجان", "كأس"),
        ("container",),
        (("used_for", "drinking"),),
    ),
    _E(
        "bottle",
        "type",
        ("bottle", "bottles"),
        ("زجاجة", "زجاجات", "قارورة"),
        ("container",),
        (("used_for", "drinking"), ("shape", "rectangle")),
    ),
    # A box is both something to carry and a spot to put things in.
    _E(
        "box",
        "type",
        ("box", "boxes", "carton"),
        ("صندوق", "صناديق", "علبة", "علب"),
        ("container",),
        (("shape", "rectangle"), ("used_for", "storing")),
    ),
    _E(
        "pen",
        "type",
        ("pen", "pens", "pencil"),
        ("قلم", "أقلام"),
        ("thing",),
        (("used_for", "writing"),),
    ),
    _E(
        "book",
        "type",
        ("book", "books"),
        ("كتاب", "كتب"),
        ("thing",),
        (("shape", "rectangle"), ("used_for", "reading")),
    ),
)

# Every kind the simulated scenes hold (issue 10), so a command can name it.
_KINDS = (
    _E("tray", "type", ("tray", "trays"), ("صينية", "صواني", "صينيه"), ("container",),
       (("shape", "rectangle"), ("used_for", "storing"))),
    _E("prism", "type", ("prism", "prisms", "wedge"), ("منشور", "موشور", "منشورات"), ("toy",),
       (("shape", "triangle"),)),
    _E("disc", "type", ("disc", "discs", "disk", "disks", "puck"), ("قرص", "أقراص"), ("toy",),
       (("shape", "circle"),)),
    _E("can", "type", ("can", "cans", "tin", "tins"),
       ("تنكة", "علبة معدنية", "علبة صفيح", "علب معدنية", "تنكات"), ("container",),
       (("shape", "rectangle"),)),
    _E("cylinder", "type", ("cylinder", "cylinders"), ("أسطوانة", "اسطوانة", "أسطوانات"),
       ("toy",), (("shape", "rectangle"),)),
    _E("sphere", "type", ("sphere", "spheres"), ("كرة مصمتة", "جسم كروي"), ("toy",),
       (("shape", "circle"),)),
)  # fmt: skip

_PLACES = (
    _E("kitchen", "place", ("kitchen",), ("مطبخ",), ("room",)),
    _E(
        "living_room",
        "place",
        ("living room", "lounge", "sitting room"),
        ("غرفة المعيشة", "غرفة الجلوس", "صالة", "صالون"),
        ("room",),
    ),
    _E("bedroom", "place", ("bedroom", "bed room"), ("غرفة النوم", "حجرة النوم"), ("room",)),
    _E("bathroom", "place", ("bathroom",), ("حمام", "دورة المياه"), ("room",)),
    _E(
        "table",
        "place",
        ("table", "tables", "desk"),
        ("طاولة", "طاولات", "منضدة", "مكتب"),
        ("furniture",),
    ),
    _E("shelf", "place", ("shelf", "shelves"), ("رف", "رفوف"), ("furniture",)),
    _E("chair", "place", ("chair", "chairs"), ("كرسي", "كراسي"), ("furniture",)),
    _E("floor", "place", ("floor", "ground"), ("أرض", "أرضية"), ("furniture",)),
    # Household rooms and furniture people send a robot to (issue 9 section 6).
    _E("closet", "place", ("closet", "closets"), ("خزانة", "خزانة الملابس"), ("furniture",)),
    _E("dining_room", "place", ("dining room",), ("غرفة الطعام", "غرفة السفرة"), ("room",)),
    _E("hallway", "place", ("hallway", "hall", "corridor"), ("ممر", "رواق", "ردهة"), ("room",)),
    _E("sofa", "place", ("sofa", "couch", "settee"), ("أريكة", "كنبة", "كنبه"), ("furniture",)),
    _E("drawer", "place", ("drawer", "drawers"), ("درج", "جارور"), ("furniture",)),
    _E("fridge", "place", ("fridge", "refrigerator"), ("ثلاجة", "براد"), ("furniture",)),
    _E("bed", "place", ("bed",), ("سرير",), ("furniture",)),
    _E("sink", "place", ("sink", "washbasin"), ("مغسلة", "حوض"), ("furniture",)),
)

_SIZES = (
    _E(
        "small",
        "size",
        ("small", "little", "tiny", "smaller", "smallest"),
        ("صغير", "صغيرة", "صغار", "أصغر"),
    ),
    _E(
        "big",
        "size",
        ("big", "large", "huge", "bigger", "biggest", "larger"),
        ("كبير", "كبيرة", "كبار", "أكبر", "ضخم"),
    ),
)

_FUNCTIONS = (
    _E("playing", "function", ("playing", "play"), ("لعب", "اللعب", "تلعب", "يلعب", "نلعب")),
    _E(
        "eating",
        "function",
        ("eating", "eat"),
        ("أكل", "الأكل", "تناول الطعام", "تأكل", "يأكل", "نأكل"),
    ),
    _E("drinking", "function", ("drinking", "drink"), ("شرب", "الشرب", "تشرب", "يشرب", "نشرب")),
    _E(
        "storing",
        "function",
        ("storing", "store", "storage", "keeping things"),
        ("تخزين", "التخزين", "حفظ الأشياء"),
    ),
    _E("writing", "function", ("writing", "write"), ("كتابة", "الكتابة", "تكتب", "يكتب")),
    _E("reading", "function", ("reading", "read"), ("قراءة", "القراءة", "تقرأ", "يقرأ")),
)

# The ten command verbs of the issue (seed 000 names ten commands) plus cancel.
# Arabic forms: masculine, feminine and plural imperatives, then the present
# forms used after "هل يمكنك أن" (can you ...).
_VERBS = (
    _E(
        "look",
        "verb",
        ("look", "looks", "looking", "watch", "observe", "view", "look at", "point at", "point to"),
        ("انظر", "أنظر", "انظري", "انظروا", "شاهد", "شاهدي", "تنظر", "راقب", "أشر", "تشير"),
    ),
    _E(
        "find",
        "verb",
        (
            "find",
            "finds",
            "finding",
            "search",
            "search for",
            "locate",
            "seek",
            "look for",
            "show me",
            "spot",
        ),
        (
            "ابحث",
            "ابحثي",
            "ابحثوا",
            "جد",
            "فتش",
            "تبحث",
            "تجد",
            "أوجد",
            "اعثر",
            "تعثر",
            "أرني",
            "أريني",
            "دور على",
            "دوري على",
            "دور عن",
        ),
    ),
    _E(
        "bring",
        "verb",
        (
            "bring",
            "brings",
            "bringing",
            "fetch",
            "get",
            "give me",
            "hand me",
            "pass me",
            "give",
            "carry",
        ),
        (
            "أحضر",
            "احضر",
            "أحضري",
            "أحضروا",
            "هات",
            "هاتي",
            "اجلب",
            "اجلبي",
            "تحضر",
            "تجلب",
            "ناولني",
            "أعطني",
            "أعطيني",
            "اعطني",
            "جب",
            "احمل",
            "جيب",
            "جيبي",
            "تجيب",
            "تجيبي",
            "جيبلي",
        ),
    ),
    _E(
        "grip",
        "verb",
        ("grip", "grab", "grasp", "hold", "pick up", "pick", "take", "catch", "seize", "lift"),
        (
            "امسك",
            "أمسك",
            "امسكي",
            "التقط",
            "التقطي",
            "خذ",
            "خذي",
            "تمسك",
            "تلتقط",
            "قبض",
            "ارفع",
            "ترفع",
        ),
    ),
    _E(
        "release",
        "verb",
        ("release", "drop", "let go", "let go of", "put down", "ungrip", "let it go", "free"),
        (
            "اترك",
            "أترك",
            "اتركي",
            "أفلت",
            "أفلتي",
            "افلت",
            "أطلق",
            "تترك",
            "تفلت",
            "ارم",
            "أسقط",
        ),
    ),
    _E(
        "track",
        "verb",
        (
            "track",
            "follow",
            "tracks",
            "tracking",
            "chase",
            "keep track of",
            "keep an eye on",
            "keep your eye on",
            "keep your eyes on",
        ),
        ("تتبع", "تتبعي", "اتبع", "تابع", "تابعي", "لاحق"),
    ),
    _E(
        "describe",
        "verb",
        ("describe", "describes", "describing", "tell me about"),
        ("صف", "صفي", "اوصف", "تصف", "وصف"),
    ),
    _E(
        "learn",
        "verb",
        ("learn", "learns", "learning", "memorize", "memorise", "remember"),
        ("تعلم", "تعلمي", "تتعلم", "احفظ", "احفظي", "تذكر", "تحفظ", "تتذكر", "تذكري"),
    ),
    _E(
        "put",
        "verb",
        (
            "put",
            "place",
            "set",
            "puts",
            "move",
            "lay",
            "leave",
            "hang",
            "hang up",
            "stick",
            "pop",
            "stash",
            "return",
        ),
        (
            "ضع",
            "ضعي",
            "ضعوا",
            "تضع",
            "حط",
            "حطي",
            "انقل",
            "تنقل",
            "أعد",
            "أرجع",
            "ارجع",
            "علق",
            "علقي",
            "تعلق",
            "خزن",
            "أعيدي",
            "أعيدوا",
            "رجع",
            "رجعي",
        ),
    ),
    _E(
        "stop",
        "verb",
        ("stop", "halt", "freeze", "stops", "stand still", "wait", "hold on", "enough"),
        ("توقف", "توقفي", "قف", "قفي", "تتوقف", "كفى", "أوقف", "انتظر", "انتظري"),
    ),
    _E(
        "cancel",
        "verb",
        ("cancel", "never mind", "nevermind", "forget it", "forget about it", "abort"),
        ("ألغ", "الغ", "ألغي", "إلغاء", "الغاء", "انس", "انسى"),
    ),
)

_QUESTIONS = (
    _E("where", "question", ("where", "whereabouts"), ("أين", "وين")),
    _E(
        "what",
        "question",
        ("what", "which"),
        ("ما", "ماذا", "ما هو", "ما هي", "ماهو", "ماهي", "أي"),
    ),
    _E("colour", "question", ("colour", "color", "colours", "colors"), ("لون", "ألوان")),
    _E("shape", "question", ("shape", "shapes", "form"), ("شكل", "أشكال")),
    _E("name", "question", ("name", "called", "named"), ("اسم", "يسمى", "تسمى", "اسمه", "اسمها")),
)

_ANSWERS = (
    _E(
        "yes",
        "answer",
        (
            "yes",
            "yeah",
            "yep",
            "yup",
            "correct",
            "right",
            "sure",
            "ok",
            "okay",
            "exactly",
            "indeed",
            "true",
            "affirmative",
            "absolutely",
            "certainly",
            "of course",
        ),
        (
            "نعم",
            "أجل",
            "بلى",
            "صحيح",
            "صح",
            "طبعا",
            "أكيد",
            "بالتأكيد",
            "ايوه",
            "أيوه",
            "تمام",
            "حسنا",
        ),
    ),
    _E(
        "no",
        "answer",
        ("no", "nope", "nah", "wrong", "incorrect", "false", "negative", "not at all", "never"),
        ("لا", "كلا", "خطأ", "غلط", "خاطئ", "أبدا", "إطلاقا"),
    ),
)

SEED_VOCABULARY: tuple[VocabularyEntry, ...] = (
    _COLOURS
    + _SHAPES
    + _CATEGORIES
    + _TYPES
    + _KINDS
    + _PLACES
    + _SIZES
    + _FUNCTIONS
    + _VERBS
    + _QUESTIONS
    + _ANSWERS
)
"""The whole starting vocabulary: colours, shapes, categories, object types,
places, sizes, functions, command verbs, question words and answers."""


# -- Arabic grammatical gender and plurals ------------------------------------------
# Gender of Arabic noun forms, "f" or "m", as written (the lexicon normalises the
# keys). Listed where the form does not tell (كوب m, أرض f), and for every seed
# object and place noun so that replies agree without guessing. Forms not listed
# take :func:`teachbot.language.arabic.guess_gender` (ة / ى / اء endings: f).
AR_GENDER: dict[str, str] = {
    # seed object types
    "تفاحة": "f", "موزة": "f", "برتقالة": "f", "كرة": "f", "طابة": "f", "مكعب": "m",
    "قالب": "m", "لبنة": "f", "سيارة": "f", "كوب": "m", "فنجان": "m", "كأس": "f",
    "زجاجة": "f", "قارورة": "f", "صندوق": "m", "علبة": "f", "قلم": "m", "كتاب": "m",
    # categories
    "شيء": "m", "طعام": "m", "غذاء": "m", "فاكهة": "f", "ثمرة": "f", "لعبة": "f",
    "دمية": "f", "وعاء": "m", "حاوية": "f", "مكان": "m", "موقع": "m", "موضع": "m",
    "غرفة": "f", "حجرة": "f", "أثاث": "m", "جسم": "m", "غرض": "m",
    # seed places
    "مطبخ": "m", "غرفة المعيشة": "f", "غرفة الجلوس": "f", "صالة": "f", "صالون": "m",
    "غرفة النوم": "f", "حجرة النوم": "f", "حمام": "m", "دورة المياه": "f", "طاولة": "f",
    "منضدة": "f", "مكتب": "m", "رف": "m", "كرسي": "m", "أرض": "f", "أرضية": "f",
    # shape nouns
    "دائرة": "f", "مربع": "m", "مستطيل": "m", "مثلث": "m", "هرم": "m", "أسطوانة": "f",
    # feminine without a feminine ending, masculine with one
    # kinds of the simulated scenes and household places
    "صينية": "f", "منشور": "m", "موشور": "m", "قرص": "m", "علبة معدنية": "f", "علبة صفيح": "f",
    "تنكة": "f", "كرة مصمتة": "f", "جسم كروي": "m", "خزانة": "f", "خزانة الملابس": "f",
    "غرفة الطعام": "f", "غرفة السفرة": "f", "ممر": "m", "رواق": "m", "ردهة": "f", "أريكة": "f",
    "كنبة": "f", "درج": "m", "جارور": "m", "ثلاجة": "f", "براد": "m", "سرير": "m",
    "مغسلة": "f", "حوض": "m",
    "شمس": "f", "يد": "f", "عين": "f", "نار": "f", "دار": "f", "ماء": "m", "مستشفى": "m",
    "مقهى": "m", "سماء": "f", "حذاء": "m", "غطاء": "m", "إناء": "m", "دواء": "m",
}  # fmt: skip

# Plural of Arabic noun forms (broken plurals cannot be guessed; sound feminine
# plurals -ات are listed too so that a reply can count them: ثلاث كرات).
AR_PLURAL: dict[str, str] = {
    "تفاحة": "تفاحات", "موزة": "موزات", "برتقالة": "برتقالات", "كرة": "كرات",
    "مكعب": "مكعبات", "قالب": "قوالب", "سيارة": "سيارات", "كوب": "أكواب",
    "فنجان": "فناجين", "كأس": "كؤوس", "زجاجة": "زجاجات", "صندوق": "صناديق", "علبة": "علب",
    "قلم": "أقلام", "كتاب": "كتب", "شيء": "أشياء", "لعبة": "ألعاب", "دمية": "دمى",
    "وعاء": "أوعية", "مكان": "أماكن", "غرفة": "غرف", "طاولة": "طاولات", "رف": "رفوف",
    "كرسي": "كراسي", "دائرة": "دوائر", "مربع": "مربعات", "مستطيل": "مستطيلات",
    "مثلث": "مثلثات", "فاكهة": "فواكه", "ثمرة": "ثمار", "جسم": "أجسام", "غرض": "أغراض",
    "صينية": "صواني", "قرص": "أقراص", "أسطوانة": "أسطوانات", "منشور": "منشورات",
    "خزانة": "خزائن", "ممر": "ممرات", "أريكة": "أرائك", "درج": "أدراج", "سرير": "أسرة",
}  # fmt: skip

# Household object nouns the robot knows as nouns but has no concept (nor any
# picture) for yet: "bring me the phone" is a command about a phone, and the
# dialogue offers to learn what one looks like (issue 9 section 6). One line
# a noun: English forms | Arabic forms (singular first) | Arabic gender. English
# nouns not listed are still told from other words by lemminflect's
# dictionary (its data ships inside the wheel); Arabic ones by position.
_HOUSEHOLD = """
phone phones mobile cellphone smartphone telephone | هاتف جوال موبايل تلفون تليفون | m
laptop laptops computer computers | حاسوب لابتوب كمبيوتر حاسب | m
plate plates dish dishes saucer | صحن صحون طبق أطباق | m
towel towels | منشفة مناشف فوطة بشكير | f
remote remotes remote control | ريموت جهاز التحكم | m
coat coats overcoat | معطف معاطف بالطو | m
key keys | مفتاح مفاتيح | m
glasses spectacles sunglasses | نظارة نظارات | f
jumper jumpers pullover hoodie | كنزة كنزات | f
fork forks | شوكة شوك | f
spoon spoons teaspoon tablespoon | ملعقة ملاعق | f
knife knives | سكين سكاكين | m
shirt shirts t-shirt blouse | قميص قمصان | m
bag bags handbag purse | حقيبة حقائب شنطة | f
pillow pillows | وسادة وسائد | f
blanket blankets duvet quilt | بطانية بطانيات لحاف | f
lamp lamps light | مصباح مصابيح لمبة | m
charger chargers cable | شاحن شواحن كابل | m
wallet wallets | محفظة محافظ | f
umbrella umbrellas | مظلة مظلات شمسية | f
jacket jackets | سترة جاكيت جاكيت | f
hat hats cap caps | قبعة قبعات طاقية | f
newspaper newspapers paper | جريدة جرائد ورقة | f
bowl bowls | زبدية سلطانية | f
tablet tablets ipad | جهاز لوحي تابلت | m
sock socks | جورب جوارب شراب | m
scarf scarves | وشاح شال | m
toothbrush toothbrushes | فرشاة فرشاة أسنان | f
toothpaste | معجون أسنان معجون | m
soap | صابون صابونة | m
watch watches | ساعة ساعات | f
clock clocks | منبه | m
notebook notebooks | دفتر دفاتر | m
television tv | تلفاز تلفزيون | m
trousers pants jeans | بنطال بنطلون | m
skirt skirts | تنورة | f
boots boot | جزمة بوت | f
tie ties | ربطة عنق | f
bread | خبز | m
milk | حليب | m
water | ماء مياه | m
juice | عصير | m
coffee | قهوة | f
tea | شاي | m
egg eggs | بيضة بيض | f
plant plants | نبتة نبات | f
mirror mirrors | مرآة | f
picture pictures photo photos | صورة صور | f
letter letters envelope | رسالة | f
card cards | بطاقة | f
doll dolls teddy | دمية دبدوب | f
puzzle puzzles | أحجية | f
pencil pencils marker crayon | قلم رصاص | m
""".strip()


def household_nouns() -> tuple[tuple[tuple[str, ...], tuple[str, ...], str], ...]:
    """The household nouns as ``(english forms, arabic forms, arabic gender)``."""
    out = []
    for line in _HOUSEHOLD.splitlines():
        en, ar, gender = (part.strip() for part in line.split("|"))
        out.append((tuple(en.split()), tuple(ar.split()), gender))
    return tuple(out)


HOUSEHOLD_NOUNS = household_nouns()
"""Household object nouns with no concept yet: ``(en forms, ar forms, gender)``.
Multi-word forms ("remote control", جهاز التحكم) are split into words, each
read as a noun: the head noun is what a reply uses."""
