"""The interface module: the teacher's advice spoken, heard by a microphone, recognised.

Cores -> systems: ``voices`` -> ``teacher_voice.TeacherVoice``; ``microphone_model`` ->
``microphone.Microphone``; ``speech_decoder`` (pocketsphinx 10-best) + ``phonetic_matcher``
(the paper's post-processing) + ``speech_cache`` -> ``speech_recognizer.SpeechRecognizer``;
``spoken_advice`` holds the three systems' vectorised cores. ``noisy_channel`` ->
``recognition_channel.RecognitionChannel`` is hearing with Table II's accuracy instead of
speech. Shared: ``audio`` (the recogniser's audio format), ``instructions`` (the 33 sentences),
``pronunciation`` (words to phonemes). ``understanding`` reads free instructions, typed or
spoken, beyond the 33 sentences (``lexicon`` + ``free_text``; phonetic match first for audio).
"""
